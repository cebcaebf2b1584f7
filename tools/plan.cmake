# firas-plan: feeds the scenario's plan to the execution level (EXEC_TASK),
# until the strategic and decision levels exist.
add_executable(firas-plan ${CMAKE_CURRENT_LIST_DIR}/firas_plan.c)
target_link_libraries(firas-plan PRIVATE firas_model firas_lcmtypes)
