# The boundary check (run by the top level once every target exists).
include(arch/boundaries.cmake)

# Log reading and run figures, shared by the summary tool and the tests.
add_library(firas_log STATIC log.c metrics.c stall.c world_latency.c)
target_include_directories(firas_log PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(firas_log PUBLIC firas_lcmtypes firas_model m)

add_executable(firas-summary firas_summary.c summary_mission.c)
target_link_libraries(firas-summary PRIVATE firas_log firas_proc PkgConfig::CJSON)

# The field's lag behind the moving world, from a run's log (world_latency.h).
add_executable(firas-world-latency firas_world_latency.c)
target_link_libraries(firas-world-latency PRIVATE firas_log firas_proc)

# Validates scenario files, or dumps one as loaded (docs/scenarios.md).
add_executable(firas-scenario-check firas_scenario_check.c)
target_link_libraries(firas-scenario-check PRIVATE firas_model firas_proc PkgConfig::CJSON)

# The run's progress line, from EXEC_STATUS and ARM_STATE (./firas run
# starts it).
add_executable(firas-progress progress.c)
target_link_libraries(firas-progress PRIVATE firas_proc m)

# A scenario's arm as an Orocos KDL chain and KDL's solvers on it: the
# reference model/ is checked against (tests/model) and timed against.
pkg_check_modules(KDL REQUIRED IMPORTED_TARGET GLOBAL orocos-kdl)
add_library(firas_kdl STATIC kdl_chain.cpp kdl_kernels.cpp)
target_include_directories(firas_kdl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(firas_kdl PUBLIC firas_model PkgConfig::KDL)

# The benchmark's measuring parts (tools/bench.sh runs them).
add_executable(firas-bench firas_bench.c bench_realtime.c)
target_link_libraries(firas-bench PRIVATE firas_task_control firas_kdl firas_log firas_proc m)

# A soak's figures from its log and its processes' memory (./firas soak).
add_executable(firas-soak-report soak_report.c)
target_link_libraries(firas-soak-report PRIVATE firas_log firas_proc m)

# A log's ARM_STATE stream, bit for bit (tools/repeat_lockstep.sh compares runs).
add_executable(firas-state-stream state_stream.c)
target_link_libraries(firas-state-stream PRIVATE firas_log firas_proc)

add_executable(firas-logger firas_logger.c)
target_link_libraries(firas-logger PRIVATE firas_proc)

# A key file for the authenticated mode (--key FILE, docs/security.md).
add_executable(firas-keygen firas_keygen.c)
target_link_libraries(firas-keygen PRIVATE firas_proc)

add_subdirectory(render)

# Whether a scenario's plan has a collision-free solution at all, op by op
# (decision/planner.h): the randomized suites' certificate.
add_executable(firas-certify firas_certify.c)
target_link_libraries(firas-certify PRIVATE firas_planner firas_proc PkgConfig::CJSON)

# The tools a user runs, installed beside the levels (cmake --install).
install(TARGETS firas-summary firas-world-latency firas-scenario-check firas-progress
  firas-bench firas-logger firas-certify firas-soak-report firas-keygen firas-state-stream RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
