# The strategic level. Until it exists (issue 8), firas-plan stands in for
# the two upper levels: it feeds the scenario's plan to the execution level
# as EXEC_TASK messages and gives up at the first stall.
add_executable(firas-plan plan.c)
target_link_libraries(firas-plan PRIVATE firas_model firas_lcmtypes)
