# The plant: the arm as ODE rigid bodies (plant.c, a library so the tests
# can drive it directly), the process's logic without the bus (node.c:
# command intake, stepping loops, watchdog, publication) and the
# firas-plant process (main.c: flags; plant_bus.c: the bytes between LCM
# and the node).
add_library(firas_plant_core STATIC plant.c)
target_include_directories(firas_plant_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(firas_plant_core PROPERTIES FIRAS_PRIVATE_TO plant)
target_link_libraries(firas_plant_core PUBLIC firas_model PkgConfig::ODE m)

add_library(firas_plant_node STATIC node.c)
set_target_properties(firas_plant_node PROPERTIES FIRAS_PRIVATE_TO plant)
target_link_libraries(firas_plant_node PUBLIC firas_plant_core firas_lcmtypes)

add_executable(firas-plant main.c plant_bus.c)
target_link_libraries(firas-plant PRIVATE firas_plant_node firas_proc)
install(TARGETS firas-plant RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
