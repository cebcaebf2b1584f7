# firas-progress: the run's progress line, from EXEC_STATUS and ARM_STATE
# (./firas run starts it). Included from tools/CMakeLists.txt.
include_guard(GLOBAL)
add_executable(firas-progress ${CMAKE_CURRENT_LIST_DIR}/progress.c)
target_link_libraries(firas-progress PRIVATE firas_lcmtypes m)
