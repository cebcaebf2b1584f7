# ---- firas-decision: the mission sequencer ---------------------------------
# Its logic without a bus (decision/mission_node.c), driven with synthetic
# ACTION_STATUS messages.
add_executable(test_mission_node ${CMAKE_CURRENT_LIST_DIR}/test_mission_node.c)
target_link_libraries(test_mission_node PRIVATE firas_mission_node firas_check_main m)
target_compile_definitions(test_mission_node PRIVATE FIRAS_TEST_DATA_DIR="${FIRAS_TEST_DATA}")
add_test(NAME decision.mission_node COMMAND test_mission_node)
# ---- end of firas-decision -------------------------------------------------
# ---- firas-decision on a private bus, against a stand-in for strategic ----
add_executable(fake_strategic ${CMAKE_CURRENT_LIST_DIR}/fake_strategic.c)
target_link_libraries(fake_strategic PRIVATE firas_lcmtypes firas_model)
add_test(NAME decision.bus
  COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/decision_bus.sh
    $<TARGET_FILE:firas-decision> $<TARGET_FILE:fake_strategic>
    ${FIRAS_TEST_DATA}/plan_ops.json)
set_tests_properties(decision.bus PROPERTIES TIMEOUT 60)
# ---- end of firas-decision on a bus ---------------------------------------

# decision/: the global planner (planner.h) on shipped and built scenes,
# its paths checked against model/'s geometry.
add_executable(test_planner ${CMAKE_CURRENT_LIST_DIR}/test_planner.c)
target_link_libraries(test_planner PRIVATE firas_planner firas_check_main m)
target_compile_definitions(test_planner PRIVATE
  FIRAS_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios")
add_test(NAME decision.planner COMMAND test_planner)

# decision/world_model.c: the world representation (OBJECTS in, WORLD out).
add_executable(test_world_model ${CMAKE_CURRENT_LIST_DIR}/test_world_model.c)
target_link_libraries(test_world_model PRIVATE firas_world_model firas_check_main m)
add_test(NAME decision.world_model COMMAND test_world_model)

# decision/replan.c: a lock planned round with the real planner, as via-points.
add_executable(test_replan ${CMAKE_CURRENT_LIST_DIR}/test_replan.c)
target_link_libraries(test_replan PRIVATE firas_mission_node firas_check_main m)
target_compile_definitions(test_replan PRIVATE
  FIRAS_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios")
add_test(NAME decision.replan COMMAND test_replan)
