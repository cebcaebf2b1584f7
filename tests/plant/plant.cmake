# Plant tests: the ODE core against the model (no bus), and the firas-plant
# process on a private LCM bus (each multi-process test in its own network
# namespace via ${FIRAS_NETNS}).
# test_plant_alloc.c counts every allocation of the process (ODE included)
# for the no-allocation-in-a-step test.
add_executable(test_plant_unit ${CMAKE_CURRENT_LIST_DIR}/test_plant_unit.c
  ${CMAKE_CURRENT_LIST_DIR}/test_plant_alloc.c)
target_link_libraries(test_plant_unit PRIVATE firas_plant_core firas_check_main)
target_compile_definitions(test_plant_unit PRIVATE
  FIRAS_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios"
  FIRAS_TEST_DATA_DIR="${FIRAS_TEST_DATA}")
add_test(NAME plant.unit COMMAND test_plant_unit)

add_executable(test_plant_bus ${CMAKE_CURRENT_LIST_DIR}/test_plant_bus.c)
target_link_libraries(test_plant_bus PRIVATE firas_model firas_lcmtypes
  firas_check_main PkgConfig::CJSON)
target_compile_definitions(test_plant_bus PRIVATE
  FIRAS_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios"
  FIRAS_TEST_DATA_DIR="${FIRAS_TEST_DATA}"
  FIRAS_PLANT_EXE="$<TARGET_FILE:firas-plant>")
add_dependencies(test_plant_bus firas-plant)
foreach(tc gravity watchdog_lockstep watchdog_realtime bad_commands
           determinism explode contact_box contact_cylinder contact_cone
           contact_sensed enclosure scenario_msg scenario_request scenario_urdf)
  add_test(NAME plant.${tc} COMMAND ${FIRAS_NETNS} $<TARGET_FILE:test_plant_bus> ${tc})
  set_tests_properties(plant.${tc} PROPERTIES TIMEOUT 120)
endforeach()
# Real-time timing checks need a core to themselves.
set_tests_properties(plant.watchdog_realtime PROPERTIES RUN_SERIAL TRUE)
# SCENARIO's 1 s period is timed on the wall clock.
set_tests_properties(plant.scenario_msg PROPERTIES RUN_SERIAL TRUE)

add_test(NAME plant.flags COMMAND ${FIRAS_NETNS} sh
  ${CMAKE_CURRENT_LIST_DIR}/plant_flags.sh $<TARGET_FILE:firas-plant>
  ${CMAKE_SOURCE_DIR}/scenarios/theta4.json)

# The process's logic without a bus (plant/node.c), through a fake plant_io_t.
add_executable(test_plant_node ${CMAKE_CURRENT_LIST_DIR}/test_plant_node.c)
target_link_libraries(test_plant_node PRIVATE firas_plant_node firas_check_main m)
target_compile_definitions(test_plant_node PRIVATE
  FIRAS_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios")
add_test(NAME plant.node COMMAND test_plant_node)

# The binding of one controller to the arm (plant/node.c), through a fake io.
add_executable(test_plant_bind ${CMAKE_CURRENT_LIST_DIR}/test_plant_bind.c)
target_link_libraries(test_plant_bind PRIVATE firas_plant_node firas_check_main m)
target_compile_definitions(test_plant_bind PRIVATE
  FIRAS_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios")
add_test(NAME plant.bind COMMAND test_plant_bind)

# shape.start: a capsule [s, t] is the same arm as one written with its
# joint moved to s (PSPs, start-pose check, the plant's ODE capsule, the
# planner's clearance, strategic's link capsules).
add_executable(test_plant_capsule_start ${CMAKE_CURRENT_LIST_DIR}/test_plant_capsule_start.c)
target_link_libraries(test_plant_capsule_start PRIVATE firas_plant_core firas_planner
  firas_strategic_node firas_check_main m)
add_test(NAME plant.capsule_start COMMAND test_plant_capsule_start)

# --lockstep takes --cpu, not --rt-priority, in every thread.
add_test(NAME plant.lockstep_cpu COMMAND ${FIRAS_NETNS} sh
  ${CMAKE_CURRENT_LIST_DIR}/lockstep_cpu.sh $<TARGET_FILE:firas-plant>
  ${CMAKE_SOURCE_DIR}/scenarios/theta4.json)
