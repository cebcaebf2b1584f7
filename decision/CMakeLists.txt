# The decision level (issues 8 and 9).

# ---- firas-decision: the mission sequencer ---------------------------------
# The scenario's plan as a mission: one ACTION per op to the strategic
# level, each followed through its ACTION_STATUS. Its logic without the bus
# (mission_node.c, private to decision/ and the tests) and the process that
# moves the bytes (main.c).
add_library(firas_mission_node STATIC mission_node.c)
target_include_directories(firas_mission_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(firas_mission_node PROPERTIES FIRAS_PRIVATE_TO decision)
target_link_libraries(firas_mission_node PUBLIC firas_model firas_lcmtypes m)

add_executable(firas-decision main.c)
target_link_libraries(firas-decision PRIVATE firas_mission_node firas_proc)
# ---- end of firas-decision -------------------------------------------------
