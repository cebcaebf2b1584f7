# firas-scenario-check: validates scenario files (docs/scenarios.md).
add_executable(firas-scenario-check ${CMAKE_CURRENT_LIST_DIR}/firas_scenario_check.c)
target_link_libraries(firas-scenario-check PRIVATE firas_model)
