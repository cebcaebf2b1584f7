# The strategic level. Until it exists (issue 8), firas-plan stands in for
# the two upper levels: it feeds the scenario's plan to the execution level
# as EXEC_TASK messages and gives up at the first stall. Its logic without
# the bus (plan_node.c, private to strategic/ and the tests) and the
# process that moves the bytes (main.c).
add_library(firas_plan_node STATIC plan_node.c)
target_include_directories(firas_plan_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(firas_plan_node PROPERTIES FIRAS_PRIVATE_TO strategic)
target_link_libraries(firas_plan_node PUBLIC firas_model firas_lcmtypes)

add_executable(firas-plan main.c)
target_link_libraries(firas-plan PRIVATE firas_plan_node firas_proc)
