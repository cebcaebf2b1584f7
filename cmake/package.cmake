# The installed package (issue 12): `cmake --install build --prefix P`.
# Each target's own rule is beside it (model/, lcmtypes/, the levels',
# tools/); here what belongs to the whole: the CMake package
# (find_package(firas) -> firas::model, firas::lcmtypes), firas.pc, the
# scenarios and the docs. Every file is relocatable: the prefix is chosen at
# install time, not at configure time.
include(CMakePackageConfigHelpers)
set(FIRAS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/firas)
set(FIRAS_DATA_DIR ${CMAKE_INSTALL_DATADIR}/firas)

install(EXPORT firasTargets NAMESPACE firas:: DESTINATION ${FIRAS_CMAKE_DIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/firasConfig.cmake.in
  ${CMAKE_BINARY_DIR}/package/firasConfig.cmake
  INSTALL_DESTINATION ${FIRAS_CMAKE_DIR}
  PATH_VARS FIRAS_DATA_DIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/package/firasConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/package/firasConfig.cmake
  ${CMAKE_BINARY_DIR}/package/firasConfigVersion.cmake DESTINATION ${FIRAS_CMAKE_DIR})

# firas.pc finds its prefix from where it lies (${pcfiledir}).
file(RELATIVE_PATH FIRAS_PC_TO_PREFIX
  ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" FIRAS_PC_TO_PREFIX "${FIRAS_PC_TO_PREFIX}")
configure_file(${CMAKE_CURRENT_LIST_DIR}/firas.pc.in ${CMAKE_BINARY_DIR}/package/firas.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/package/firas.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios DESTINATION ${FIRAS_DATA_DIR})
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${FIRAS_DATA_DIR}/docs)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${FIRAS_DATA_DIR}/docs)
