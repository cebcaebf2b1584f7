# The strategic level. Until it exists (issue 8), firas-plan stands in for
# the two upper levels: it feeds the scenario's plan to the execution level
# as EXEC_TASK messages and gives up at the first stall. Its logic without
# the bus (plan_node.c, private to strategic/ and the tests) and the
# process that moves the bytes (main.c).
add_library(firas_plan_node STATIC plan_node.c)
target_include_directories(firas_plan_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(firas_plan_node PROPERTIES FIRAS_PRIVATE_TO strategic)
target_link_libraries(firas_plan_node PUBLIC firas_model firas_lcmtypes)

add_executable(firas-plan plan_main.c)
target_link_libraries(firas-plan PRIVATE firas_plan_node firas_proc)

# The strategic level (paper II.3, III): its logic without the bus
# (node.c, action.c and the geometry it reasons on: the active set,
# staging, unlocking; private to strategic/ and its tests) and the process.
add_library(firas_strategic_node STATIC node.c action.c geometry.c
  active_set.c unlock.c)
target_include_directories(firas_strategic_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(firas_strategic_node PROPERTIES FIRAS_PRIVATE_TO strategic)
target_link_libraries(firas_strategic_node PUBLIC firas_model firas_lcmtypes m)

add_executable(firas-strategic main.c)
target_link_libraries(firas-strategic PRIVATE firas_strategic_node firas_proc)
