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

# The decision level (issues 8 and 9).

# ---- firas-decision: the mission sequencer ---------------------------------
# The scenario's plan as a mission: one ACTION per op to the strategic
# level, each followed through its ACTION_STATUS. Its logic without the bus
# (mission_node.c, private to decision/ and the tests) and the process that
# moves the bytes (main.c).
# mission_node.c: the sequence; mission_retry.c: what a failed action
# leads to; mission_report.c: the lines and MISSION_STATUS;
# mission_journal.c: the journal a restart resumes from; replan.c: the
# global planner's path as via-points.
add_library(firas_mission_node STATIC mission_node.c mission_retry.c mission_report.c
  mission_journal.c replan.c)
target_include_directories(firas_mission_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(firas_mission_node PROPERTIES FIRAS_PRIVATE_TO decision)
target_link_libraries(firas_mission_node PUBLIC firas_model firas_lcmtypes firas_planner m)

# The world representation (world_model.c): OBJECTS in, WORLD out.
add_library(firas_world_model STATIC world_model.c)
target_include_directories(firas_world_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(firas_world_model PROPERTIES FIRAS_PRIVATE_TO decision)
target_link_libraries(firas_world_model PUBLIC firas_lcmtypes m)

# world_bus.c: the world representation's bytes (OBJECTS in, WORLD out).
add_executable(firas-decision main.c world_bus.c mission_bus.c)
target_link_libraries(firas-decision PRIVATE firas_mission_node firas_world_model firas_proc)
install(TARGETS firas-decision RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# ---- end of firas-decision -------------------------------------------------
