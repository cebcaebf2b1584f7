# The strategic level without a bus: geometry, active set, unlocking
# candidates, the node driven through its calls.
add_executable(test_strategic ${CMAKE_CURRENT_LIST_DIR}/test_strategic.c)
target_link_libraries(test_strategic PRIVATE firas_strategic_node firas_check_main m)
target_compile_definitions(test_strategic PRIVATE
  FIRAS_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios")
add_test(NAME strategic.node COMMAND test_strategic)
