# firas_shared_from_archive(TARGET ARCHIVE EXPORT_NAME [PUBLIC_LIBS...]):
# the shared library lib<ARCHIVE>.so made of the static ARCHIVE linked whole
# (every object, whatever it uses of itself), over PUBLIC_LIBS (linked
# first, so that what they define is not taken again from an archive), with
# the archive's own dependencies on its link line and so in its DT_NEEDED,
# not in its users'. What cmake --install gives another program
# (model/CMakeLists.txt says why shared); installed headers: include/.
function(firas_shared_from_archive target archive export_name)
  add_library(${target} SHARED ${PROJECT_SOURCE_DIR}/cmake/whole_archive.c)
  target_link_libraries(${target} PUBLIC ${ARGN})
  if(CMAKE_VERSION VERSION_LESS 3.24) # no $<LINK_LIBRARY:WHOLE_ARCHIVE> yet
    target_link_libraries(${target} PRIVATE -Wl,--whole-archive ${archive} -Wl,--no-whole-archive)
  else()
    target_link_libraries(${target} PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,${archive}>")
  endif()
  target_include_directories(${target} INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(${archive} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${archive} EXPORT_NAME ${export_name}
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR} INSTALL_RPATH "$ORIGIN")
endfunction()
