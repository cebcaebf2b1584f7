# ---- firas_planner: the global planner (planner.h) ---------------------
# OMPL's RRTConnect in joint space behind a C header, on model/'s geometry:
# the decision level's replanning and the suites' certificate
# (tools/firas-certify). Public: tools and the decision process link it.
find_package(ompl REQUIRED)
add_library(firas_planner STATIC planner.cpp)
target_include_directories(firas_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# OMPL_INCLUDE_DIRS also names /usr/include, which must not become -isystem.
target_include_directories(firas_planner SYSTEM PRIVATE ${OMPL_INCLUDE_DIR})
# libompl alone: Debian's omplConfig.cmake also names boost's .so links,
# which libompl-dev does not install (libompl.so brings its own boost).
list(GET OMPL_LIBRARIES 0 FIRAS_OMPL_LIBRARY)
target_link_libraries(firas_planner PUBLIC firas_model PRIVATE ${FIRAS_OMPL_LIBRARY} Eigen3::Eigen)
