# The levels' logic without a bus, driven directly: the plant's node
# (plant/node.h) through a fake io, firas-plan's (strategic/plan_node.h).
add_executable(test_nodes ${CMAKE_CURRENT_LIST_DIR}/test_nodes.c)
target_link_libraries(test_nodes PRIVATE firas_plant_node firas_plan_node
  firas_check_main m)
target_compile_definitions(test_nodes PRIVATE
  FIRAS_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios")
add_test(NAME nodes.plant_and_plan COMMAND test_nodes)
