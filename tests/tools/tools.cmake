# The tools' command lines that other tools read (firas-scenario-check --json,
# firas-summary --series).
add_test(NAME tools.scenario_json
  COMMAND ${CMAKE_CURRENT_LIST_DIR}/test_tools_scenario_json.sh
          $<TARGET_FILE:firas-scenario-check> ${FIRAS_TEST_DATA}/objects.json
          ${CMAKE_SOURCE_DIR}/scenarios/theta4.json
          ${FIRAS_TEST_DATA}/bad/mass_negative.json)
# docs/scenarios.md's PSP counts of the shipped arms, against the loader's.
add_test(NAME tools.docs_psp_counts
  COMMAND ${CMAKE_CURRENT_LIST_DIR}/test_docs_psp_counts.sh
          $<TARGET_FILE:firas-scenario-check> ${CMAKE_SOURCE_DIR})
add_test(NAME tools.series
  COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/test_tools_series.sh ${CMAKE_BINARY_DIR}
          ${CMAKE_SOURCE_DIR}/scenarios/obstacle.json)
set_tests_properties(tools.series PROPERTIES TIMEOUT 120)
# ./firas bench's lines and table (the format, not the figures).
add_test(NAME tools.bench_format
  COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/test_bench_format.sh ${CMAKE_BINARY_DIR})
set_tests_properties(tools.bench_format PROPERTIES TIMEOUT 300)
# Figures and verdict per operation of the plan (strategic's logs), and per
# task without strategic, from synthetic logs (firas_run_metrics, firas-summary).
add_executable(test_tools_ops ${CMAKE_CURRENT_LIST_DIR}/test_tools_ops.c)
target_link_libraries(test_tools_ops PRIVATE firas_log firas_check_main PkgConfig::CJSON m)
add_test(NAME tools.ops
  COMMAND test_tools_ops $<TARGET_FILE:firas-summary> ${CMAKE_SOURCE_DIR}/scenarios/theta4.json)

# What holds the arm at a stall (tools/stall.c), from a log built in memory.
add_executable(test_stall ${CMAKE_CURRENT_LIST_DIR}/test_stall.c)
target_link_libraries(test_stall PRIVATE firas_log firas_check_main m)
add_test(NAME tools.stall COMMAND test_stall ${CMAKE_SOURCE_DIR}/scenarios/trap.json)

# ./firas soak, 21 s: its report's format and nothing left running
# (test_soak.sh). The 10-minute soak is a benchmark, not in ctest unless
# configured with -DFIRAS_SOAK_BENCH=ON (then ctest -R bench.soak_10min;
# ctest -E bench leaves it out); docs/benchmarks.md has its figures.
add_test(NAME tools.soak COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/test_soak.sh
  ${CMAKE_SOURCE_DIR})
set_tests_properties(tools.soak PROPERTIES TIMEOUT 180)
option(FIRAS_SOAK_BENCH "register the 10-minute soak as ctest bench.soak_10min" OFF)
if(FIRAS_SOAK_BENCH)
  add_test(NAME bench.soak_10min COMMAND ${FIRAS_NETNS} ${CMAKE_CURRENT_LIST_DIR}/test_soak.sh
    ${CMAKE_SOURCE_DIR} 10)
  set_tests_properties(bench.soak_10min PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
endif()
