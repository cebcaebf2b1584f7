# decision/: the global planner (planner.h) on shipped and built scenes,
# its paths checked against model/'s geometry.
add_executable(test_planner ${CMAKE_CURRENT_LIST_DIR}/test_planner.c)
target_link_libraries(test_planner PRIVATE firas_planner firas_check_main m)
target_compile_definitions(test_planner PRIVATE
  FIRAS_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios")
add_test(NAME decision.planner COMMAND test_planner)
