# Plant tests: the ODE core against the model (no bus), and the firas-plant
# process on a private LCM bus (each multi-process test in its own network
# namespace via ${FIRAS_NETNS}).
add_executable(test_plant_unit ${CMAKE_CURRENT_LIST_DIR}/test_plant_unit.c)
target_link_libraries(test_plant_unit PRIVATE firas_plant_core PkgConfig::CHECK)
target_compile_definitions(test_plant_unit PRIVATE
  FIRAS_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios")
add_test(NAME plant.unit COMMAND test_plant_unit)

add_executable(test_plant_bus ${CMAKE_CURRENT_LIST_DIR}/test_plant_bus.c)
target_link_libraries(test_plant_bus PRIVATE firas_model firas_lcmtypes
  PkgConfig::CHECK PkgConfig::CJSON)
target_compile_definitions(test_plant_bus PRIVATE
  FIRAS_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios"
  FIRAS_PLANT_EXE="$<TARGET_FILE:firas-plant>")
add_dependencies(test_plant_bus firas-plant)
foreach(tc gravity watchdog_lockstep watchdog_realtime bad_commands
           determinism explode)
  add_test(NAME plant.${tc} COMMAND ${FIRAS_NETNS} $<TARGET_FILE:test_plant_bus> ${tc})
  set_tests_properties(plant.${tc} PROPERTIES TIMEOUT 120)
endforeach()
# Real-time timing checks need a core to themselves.
set_tests_properties(plant.watchdog_realtime PROPERTIES RUN_SERIAL TRUE)

add_test(NAME plant.flags COMMAND ${FIRAS_NETNS} sh
  ${CMAKE_CURRENT_LIST_DIR}/plant_flags.sh $<TARGET_FILE:firas-plant>
  ${CMAKE_SOURCE_DIR}/scenarios/theta4.json)
