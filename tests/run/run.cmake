# Each shipped scenario end to end (plant, execution, strategic, decision,
# the recorder),
# judged from the log.
# Scenario, log, model and figures of a logged run (also for tools/ux).
add_library(firas_run_fixture STATIC ${CMAKE_CURRENT_LIST_DIR}/run_fixture.c)
target_include_directories(firas_run_fixture PUBLIC ${CMAKE_CURRENT_LIST_DIR})
target_link_libraries(firas_run_fixture PUBLIC firas_log firas_check_main m)

add_executable(test_run ${CMAKE_CURRENT_LIST_DIR}/test_run.c)
target_link_libraries(test_run PRIVATE firas_run_fixture)
foreach(s theta4 rotheta2 ram obstacle theta4_enclosure saturation ram_obstacles
    arm7 wall trap path inside attitude clutter goal_near_object moving mission
    panda_shelf ur5_table)
  add_test(NAME run.${s}
    COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/run_scenario.sh ${CMAKE_BINARY_DIR}
            ${CMAKE_SOURCE_DIR}/scenarios/${s}.json)
  set_tests_properties(run.${s} PROPERTIES TIMEOUT 120)
endforeach()

# The decision level: a lock strategic cannot solve, handed up, replanned
# (OMPL) and its via-points followed to the goal; a goal in a closed box:
# NO_PATH, the arm held, the run's exit status 1.
add_test(NAME run.deep_trap
  COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/run_scenario.sh ${CMAKE_BINARY_DIR}
          ${CMAKE_SOURCE_DIR}/scenarios/deep_trap.json --expect-replan 1)
set_tests_properties(run.deep_trap PROPERTIES TIMEOUT 120)
add_test(NAME run.no_path
  COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/expect_mission_failed.sh ${CMAKE_BINARY_DIR}
          ${CMAKE_SOURCE_DIR}/scenarios/no_path.json --expect-no-path 1)
set_tests_properties(run.no_path PROPERTIES TIMEOUT 120)

# Faults: the execution process killed mid-run and restarted.
add_executable(test_fault ${CMAKE_CURRENT_LIST_DIR}/test_fault.c)
target_link_libraries(test_fault PRIVATE firas_run_fixture)
add_test(NAME run.kill_execution
  COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/kill_execution.sh ${CMAKE_BINARY_DIR}
          ${CMAKE_SOURCE_DIR}/scenarios/theta4.json)
set_tests_properties(run.kill_execution PROPERTIES TIMEOUT 60)

# One controller holds the arm (issue 10), judged from the bus: an intruder
# answering every state, a second execution mid-run, a log replayed at 4x;
# keyed: with --key, forged commands (no MAC, a wrong key) and a keyed log
# of another run replayed at 4x change nothing.
add_executable(intruder ${CMAKE_CURRENT_LIST_DIR}/intruder.c)
target_link_libraries(intruder PRIVATE firas_lcmtypes)
add_executable(bind_judge ${CMAKE_CURRENT_LIST_DIR}/bind_judge.c)
target_link_libraries(bind_judge PRIVATE firas_lcmtypes)
foreach(mode intruder second replay replay1 strategic decision keyed)
  add_test(NAME run.bind_${mode}
    COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/bind.sh ${CMAKE_BINARY_DIR}
            ${CMAKE_SOURCE_DIR}/scenarios/theta4.json ${mode})
  set_tests_properties(run.bind_${mode} PROPERTIES TIMEOUT 180)
endforeach()

# The strategic level's scenarios without its unlocking: the execution
# level alone stalls where the paper says it does (inside the U; on the
# plate), the strategic level's business (run.trap, run.wall reach them).
foreach(case "trap;u;inside" "wall;plate;")
  list(GET case 0 s)
  list(GET case 1 object)
  list(GET case 2 where)
  add_test(NAME run.${s}_without_unlocking
    COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/expect_locked.sh ${CMAKE_BINARY_DIR}
            ${CMAKE_SOURCE_DIR}/scenarios/${s}.json ${object} ${where})
  set_tests_properties(run.${s}_without_unlocking PROPERTIES TIMEOUT 120)
endforeach()

# A goal 10 cm from a box that the last links pass close to at the goal:
# without the goal-aware repulsion the arm rests short of it, held by the
# box, whatever the unlocking tries (run.goal_near_object reaches it).
add_test(NAME run.goal_near_object_without_goal_aware
  COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/without_goal_aware.sh ${CMAKE_BINARY_DIR}
          ${CMAKE_SOURCE_DIR}/scenarios/goal_near_object.json box)
set_tests_properties(run.goal_near_object_without_goal_aware PROPERTIES TIMEOUT 120)

# Faults: the strategic level killed mid-action and restarted.
add_executable(test_strategic_fault ${CMAKE_CURRENT_LIST_DIR}/test_strategic_fault.c)
target_link_libraries(test_strategic_fault PRIVATE firas_run_fixture)
add_test(NAME run.kill_strategic
  COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/kill_strategic.sh ${CMAKE_BINARY_DIR}
          ${CMAKE_SOURCE_DIR}/scenarios/obstacle.json)
set_tests_properties(run.kill_strategic PROPERTIES TIMEOUT 60)

# Faults: the decision level killed mid-mission and restarted (it resumes
# from its journal), then the strategic level: the mission completes.
add_executable(test_mission_fault ${CMAKE_CURRENT_LIST_DIR}/test_mission_fault.c)
target_link_libraries(test_mission_fault PRIVATE firas_run_fixture)
add_test(NAME run.kill_decision
  COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/kill_decision.sh ${CMAKE_BINARY_DIR}
          ${CMAKE_SOURCE_DIR}/scenarios/mission.json)
set_tests_properties(run.kill_decision PROPERTIES TIMEOUT 120)

# Any serial chain: a generated 12-joint spatial arm, end to end.
add_executable(make_chain ${CMAKE_CURRENT_LIST_DIR}/make_chain.c)
target_link_libraries(make_chain PRIVATE firas_test_fixtures)
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/chain12.json
  COMMAND make_chain 12 ${CMAKE_BINARY_DIR}/chain12.json DEPENDS make_chain)
add_custom_target(chain12_scenario ALL DEPENDS ${CMAKE_BINARY_DIR}/chain12.json)
add_test(NAME run.chain12
  COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/run_scenario.sh ${CMAKE_BINARY_DIR}
          ${CMAKE_BINARY_DIR}/chain12.json)
set_tests_properties(run.chain12 PROPERTIES TIMEOUT 120)

# Fig. 5's other half: without the barrier the joint hits its end stop.
add_test(NAME run.saturation_without_barrier
  COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/without_barrier.sh ${CMAKE_BINARY_DIR}
          ${CMAKE_SOURCE_DIR}/scenarios/saturation.json j3)
set_tests_properties(run.saturation_without_barrier PROPERTIES TIMEOUT 120)

# Seeded scenes of the three arms with boxes, cylinders and spheres on
# their way, each certified solvable by firas-certify (the others are
# counted apart, not run), each run in the three columns (execution alone,
# + strategic, + decision), two at a time, each on a private bus of its own:
# stalls are the upper levels' business; contacts, limit hits, a process
# failed and tick gaps in a log (another run's plant on its bus) fail the
# test (each run judged from its log by firas-summary).
add_test(NAME run.random_scenes
  COMMAND ${FIRAS_NETNS} env FIRAS_BUILD_DIR=${CMAKE_BINARY_DIR}
          python3 ${CMAKE_SOURCE_DIR}/tools/random_scenes.py --seed 1 --count 3 --arm all
          -j 2 --check)
set_tests_properties(run.random_scenes PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)

# The evolving world (issue 9): moving.json judged from its log (the truth
# follows the scenario's motions, the field follows WORLD within a few
# ticks), and the same run with execution ignoring WORLD touching the block.
add_executable(test_evolving_world ${CMAKE_CURRENT_LIST_DIR}/test_evolving_world.c)
target_link_libraries(test_evolving_world PRIVATE firas_run_fixture)
add_test(NAME run.moving_world
  COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/moving_world.sh ${CMAKE_BINARY_DIR}
          ${CMAKE_SOURCE_DIR}/scenarios/moving.json block)
set_tests_properties(run.moving_world PROPERTIES TIMEOUT 240)

# Supervision: `./firas run` SIGKILLed mid-run leaves none of its
# processes behind (they die with their launcher).
add_test(NAME run.kill_launcher
  COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/kill_launcher.sh ${CMAKE_SOURCE_DIR}
          ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}/scenarios/mission.json)
set_tests_properties(run.kill_launcher PROPERTIES TIMEOUT 60)

# Supervision: the recorder SIGKILLed mid-run fails the run (status 3, the
# log called incomplete), never a verdict from a log that stops early.
add_test(NAME run.kill_recorder
  COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/kill_recorder.sh ${CMAKE_SOURCE_DIR}
          ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}/scenarios/mission.json)
set_tests_properties(run.kill_recorder PROPERTIES TIMEOUT 60)

# Faults: the recorder killed and restarted into a second log (the fault
# matrix's rows): the joined log judges the run and names its gap.
add_test(NAME run.fault_recorder
  COMMAND ${CMAKE_CURRENT_LIST_DIR}/fault_recorder.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(run.fault_recorder PROPERTIES TIMEOUT 90)

# Faults: the decision level restarted without its journal (a new mission):
# strategic refuses its lower action ids until it goes on above them.
add_test(NAME run.restart_decision_fresh
  COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/restart_decision_fresh.sh ${CMAKE_BINARY_DIR}
          ${CMAKE_SOURCE_DIR}/scenarios/mission.json)
set_tests_properties(run.restart_decision_fresh PROPERTIES TIMEOUT 150)

# Lockstep under load: two runs, one with every core busy, identical
# ARM_STATE streams (alone: it loads the machine on purpose).
add_test(NAME run.lockstep_under_load
  COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/lockstep_load.sh ${CMAKE_BINARY_DIR}
          ${CMAKE_SOURCE_DIR}/scenarios/theta4.json)
set_tests_properties(run.lockstep_under_load PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

# Packet loss (./firas run --drop-percent, nftables in the test's private
# namespace): lockstep and real time at 10 % reach with no contact; real
# time at 30 % ends safely and says why.
foreach(case "lockstep;10;reach" "realtime;10;reach" "realtime;30;safe")
  list(GET case 0 mode)
  list(GET case 1 percent)
  list(GET case 2 expect)
  add_test(NAME run.loss_${mode}_${percent}
    COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/loss.sh ${CMAKE_BINARY_DIR}
            ${CMAKE_SOURCE_DIR}/scenarios/obstacle.json ${mode} ${percent} ${expect})
  set_tests_properties(run.loss_${mode}_${percent} PROPERTIES TIMEOUT 240)
endforeach()

# Lockstep through every level (docs/lockstep.md): two runs of the
# multi-level mission, the first with every core busy, the second quiet:
# the whole ARM_STATE stream identical, bit for bit, the stop tick
# included (tools/repeat_lockstep.sh; alone: it loads the machine).
add_test(NAME run.repeat_lockstep
  COMMAND ${FIRAS_NETNS} env FIRAS_BUILD_DIR=${CMAKE_BINARY_DIR} FIRAS_REPEAT_LOAD=odd
          ${CMAKE_SOURCE_DIR}/tools/repeat_lockstep.sh ${CMAKE_SOURCE_DIR}/firas
          ${CMAKE_BINARY_DIR}/bin 2 ${CMAKE_SOURCE_DIR}/scenarios/mission.json)
set_tests_properties(run.repeat_lockstep PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)

# Lockstep with an evolving world (docs/lockstep.md: each level uses the
# WORLD of the very tick): two runs of moving.json, the first with every
# core busy, the second quiet: the whole ARM_STATE stream identical.
add_test(NAME run.repeat_lockstep_moving
  COMMAND ${FIRAS_NETNS} env FIRAS_BUILD_DIR=${CMAKE_BINARY_DIR} FIRAS_REPEAT_LOAD=odd
          ${CMAKE_SOURCE_DIR}/tools/repeat_lockstep.sh ${CMAKE_SOURCE_DIR}/firas
          ${CMAKE_BINARY_DIR}/bin 2 ${CMAKE_SOURCE_DIR}/scenarios/moving.json)
set_tests_properties(run.repeat_lockstep_moving PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
