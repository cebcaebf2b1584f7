# The run as a user sees it: ./firas run (progress, log, frames, summary),
# Ctrl-C mid-run, replay, plots, --help of every level, the lcm-spy jar.
# Multi-process tests run inside ${FIRAS_NETNS}; logs are judged by
# tests/tools/test_ux_log.c with the log reader.

add_executable(test_ux_log ${CMAKE_CURRENT_LIST_DIR}/test_ux_log.c)
target_link_libraries(test_ux_log PRIVATE firas_run_fixture)

set(ux_scenario ${CMAKE_SOURCE_DIR}/scenarios/theta4.json)
add_test(NAME ux.run
  COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/test_ux_run.sh ${CMAKE_BINARY_DIR} ${ux_scenario})
add_test(NAME ux.sigint
  COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/test_ux_sigint.sh ${CMAKE_BINARY_DIR} ${ux_scenario})
add_test(NAME ux.replay
  COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/test_ux_replay.sh ${CMAKE_BINARY_DIR} ${ux_scenario})
add_test(NAME ux.tty
  COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/test_ux_tty.sh ${CMAKE_BINARY_DIR} ${ux_scenario})
add_test(NAME ux.help COMMAND ${CMAKE_CURRENT_LIST_DIR}/test_ux_help.sh ${CMAKE_BINARY_DIR})
add_test(NAME ux.plot
  COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/test_ux_plot.sh ${CMAKE_BINARY_DIR} ${ux_scenario})
set_tests_properties(ux.run ux.sigint ux.replay ux.plot ux.tty PROPERTIES TIMEOUT 180)
set_tests_properties(ux.replay ux.tty PROPERTIES SKIP_RETURN_CODE 77)
# The sigint test's real-time run wants the machine to itself.
set_tests_properties(ux.sigint PROPERTIES RUN_SERIAL TRUE)

if(TARGET firas_lcmtypes_jar)
  # What lcm-spy does to find the types: LCM's Java class discovery.
  add_test(NAME ux.spy_jar
    COMMAND ${CMAKE_CURRENT_LIST_DIR}/test_ux_jar.sh ${LCM_JAR}
            ${CMAKE_BINARY_DIR}/lcmtypes/firas_lcmtypes.jar
            ${CMAKE_SOURCE_DIR}/lcmtypes)
endif()

# Two lockstep runs of theta4: the same states, the same end, 0.5 s of sim
# time (500 ticks) after the mission's (./firas run's RUN_TAIL_S).
add_executable(log_digest ${CMAKE_CURRENT_LIST_DIR}/log_digest.c)
target_link_libraries(log_digest PRIVATE firas_log)
add_test(NAME ux.repeat
  COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/test_ux_repeat.sh ${CMAKE_BINARY_DIR}
          ${ux_scenario} 500)
set_tests_properties(ux.repeat PROPERTIES TIMEOUT 240)

# docs/scripting.md: the Python example following a real run over LCM.
add_test(NAME ux.scripting
  COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/test_scripting.sh ${CMAKE_BINARY_DIR} ${ux_scenario})
set_tests_properties(ux.scripting PROPERTIES TIMEOUT 200)

# ./firas run --set KEY=VALUE: what ran, from the log.
add_test(NAME ux.set
  COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/test_ux_set.sh ${CMAKE_BINARY_DIR} ${ux_scenario})
set_tests_properties(ux.set PROPERTIES TIMEOUT 180)
