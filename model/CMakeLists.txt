# The shared numeric library: scenario loading (C), kinematics and
# dynamics (C++17/Eigen behind the C header include/firas/model.h), the
# world's primitives. Its public headers: model/include/firas/.
add_library(firas_model STATIC status.c scenario.c kinematics.cpp world.cpp psps.c
  attitude.cpp motion.c)
target_sources(firas_model PRIVATE field.c)
target_include_directories(firas_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(firas_model PUBLIC PkgConfig::CJSON m PRIVATE Eigen3::Eigen)
# The scenario loader by concern and the world model by operation
# (scenario_internal.h and world_internal.hpp say which file holds what).
target_sources(firas_model PRIVATE scenario_json.c scenario_arm.c
  scenario_objects.c scenario_run.c scenario_checks.c scenario_override.c clearance.c
  world_superquadric.cpp world_distance.cpp world_envelope.cpp world_mesh.cpp)
set_target_properties(firas_model PROPERTIES POSITION_INDEPENDENT_CODE ON)
# A scenario's arm from a URDF file (urdf.cpp): urdfdom parses it.
target_sources(firas_model PRIVATE urdf.cpp urdf_expand.c)
target_link_libraries(firas_model PRIVATE PkgConfig::URDFDOM)
# The capsule around a link's collision geometry (capsule.h); mesh files
# through assimp, which no user of the library sees.
target_sources(firas_model PRIVATE capsule.cpp mesh_file.c)
target_link_libraries(firas_model PRIVATE PkgConfig::ASSIMP)

# ---- installed (cmake --install; cmake/package.cmake) ----------------------
# The installed model library is shared, libfiras_model.so, made of the
# archive above whole: a program built against it then needs on its own link
# line none of the archive's private dependencies (Eigen, cJSON, libstdc++,
# whatever a new source file of model/ adds), and a dependency added here
# needs no change to firas.pc or firasConfig.cmake. The build tree keeps
# linking the archive: the tests count model/'s allocations by wrapping
# malloc at link time, which a shared library would escape.
firas_shared_from_archive(firas_model_shared firas_model model)
install(TARGETS firas_model_shared EXPORT firasTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/firas DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")
