# Log reading and run figures, shared by the summary tool and the tests.
add_library(firas_log STATIC log.c metrics.c)
target_link_libraries(firas_log PUBLIC firas_lcmtypes firas_model m)

add_executable(firas-summary firas_summary.c)
target_link_libraries(firas-summary PRIVATE firas_log PkgConfig::CJSON)

include(${CMAKE_CURRENT_LIST_DIR}/scenario_check.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/plan.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/progress.cmake)

add_executable(firas-bench firas_bench.c)
target_link_libraries(firas-bench PRIVATE firas_control firas_lcmtypes)

add_executable(firas-logger firas_logger.c)
target_link_libraries(firas-logger PRIVATE firas_lcmtypes)

add_subdirectory(render)
