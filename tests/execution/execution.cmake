# execution/: the control law (test_control), the process logic without a
# bus (test_exec), and the process on a private bus (netns.sh).
add_executable(test_control ${CMAKE_CURRENT_LIST_DIR}/test_control.c
  ${CMAKE_CURRENT_LIST_DIR}/joint_sim.c ${FIRAS_WRAP_ALLOC})
target_link_libraries(test_control PRIVATE firas_control firas_check_main m
  ${FIRAS_WRAP_ALLOC_FLAGS})
target_compile_definitions(test_control PRIVATE
  FIRAS_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios")
add_test(NAME execution.control_law COMMAND test_control)

# The field of forces: obstacle potentials (both forms), voids, joint-limit
# barriers, clamp, approach-speed bound, energy, allocation, tick time.
add_executable(test_control_field ${CMAKE_CURRENT_LIST_DIR}/test_control_field.c
  ${CMAKE_CURRENT_LIST_DIR}/joint_sim.c ${FIRAS_WRAP_ALLOC})
target_link_libraries(test_control_field PRIVATE firas_control firas_check_main m
  ${FIRAS_WRAP_ALLOC_FLAGS})
target_compile_definitions(test_control_field PRIVATE
  FIRAS_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios")
add_test(NAME execution.control_field COMMAND test_control_field)
set_tests_properties(execution.control_field PROPERTIES TIMEOUT 300)

add_executable(test_exec ${CMAKE_CURRENT_LIST_DIR}/test_exec.c ${FIRAS_WRAP_ALLOC})
target_link_libraries(test_exec PRIVATE firas_exec firas_check_main m
  ${FIRAS_WRAP_ALLOC_FLAGS})
target_compile_definitions(test_exec PRIVATE
  FIRAS_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios")
add_test(NAME execution.process_logic COMMAND test_exec)

# The process on a private bus against a tiny fake plant.
add_executable(exec_fakeplant ${CMAKE_CURRENT_LIST_DIR}/exec_fakeplant.c)
target_link_libraries(exec_fakeplant PRIVATE firas_model firas_lcmtypes)
add_test(NAME execution.fake_plant
  COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/execution_smoke.sh
          ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}/scenarios/theta4.json)
set_tests_properties(execution.fake_plant PROPERTIES TIMEOUT 60)

# The closed loop: plant --lockstep, execution, strategic, decision; firas-decision must exit 0.
if(TARGET firas-plant)
  add_test(NAME execution.closed_loop_theta4
    COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/execution_closed_loop.sh
            ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}/scenarios/theta4.json)
  set_tests_properties(execution.closed_loop_theta4 PROPERTIES TIMEOUT 90)
endif()

# The broad phase of the field changes no bit of a tick (against the full
# evaluation); the warm-started distances stay within 1e-9 of the cold ones.
add_executable(test_control_broadphase ${CMAKE_CURRENT_LIST_DIR}/test_control_broadphase.c
  ${FIRAS_WRAP_ALLOC})
target_link_libraries(test_control_broadphase PRIVATE firas_control firas_check_main m
  ${FIRAS_WRAP_ALLOC_FLAGS})
target_compile_definitions(test_control_broadphase PRIVATE
  FIRAS_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios")
add_test(NAME execution.control_broadphase COMMAND test_control_broadphase)
set_tests_properties(execution.control_broadphase PROPERTIES TIMEOUT 300)

# Task set-up off the tick: the atomic field swap under a concurrent
# preparation, the task and its field starting together, the lockstep wait,
# no allocation on the tick path.
add_executable(test_task_setup ${CMAKE_CURRENT_LIST_DIR}/test_task_setup.c
  ${FIRAS_WRAP_ALLOC})
target_link_libraries(test_task_setup PRIVATE firas_task_worker firas_exec
  firas_check_main m ${FIRAS_WRAP_ALLOC_FLAGS})
target_compile_definitions(test_task_setup PRIVATE
  FIRAS_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios")
add_test(NAME execution.task_setup COMMAND test_task_setup)
set_tests_properties(execution.task_setup PROPERTIES TIMEOUT 120)

# The attitude potential and the joint posture attraction: exact gradients,
# damping and stiffness bounds, energy, RAM holding an axis or a frame,
# posture on a redundant arm, off means off, no allocation.
add_executable(test_control_attitude ${CMAKE_CURRENT_LIST_DIR}/test_control_attitude.c
  ${CMAKE_CURRENT_LIST_DIR}/joint_sim.c ${FIRAS_WRAP_ALLOC})
target_link_libraries(test_control_attitude PRIVATE firas_control firas_check_main m
  ${FIRAS_WRAP_ALLOC_FLAGS})
target_compile_definitions(test_control_attitude PRIVATE
  FIRAS_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios")
add_test(NAME execution.control_attitude COMMAND test_control_attitude)
set_tests_properties(execution.control_attitude PROPERTIES TIMEOUT 300)
