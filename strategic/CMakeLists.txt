# The strategic level (paper II.3, III): its logic without the bus
# (node.c, action.c and the geometry it reasons on: the active set,
# staging, unlocking; private to strategic/ and its tests) and the process.
add_library(firas_strategic_node STATIC node.c action.c geometry.c
  active_set.c unlock.c)
target_include_directories(firas_strategic_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(firas_strategic_node PROPERTIES FIRAS_PRIVATE_TO strategic)
target_link_libraries(firas_strategic_node PUBLIC firas_model firas_lcmtypes m)

add_executable(firas-strategic main.c strategic_bus.c lockstep.c)
target_link_libraries(firas-strategic PRIVATE firas_strategic_node firas_proc)
install(TARGETS firas-strategic RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
