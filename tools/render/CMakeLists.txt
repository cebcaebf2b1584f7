# firas-render (issue 4): the scene off-screen with OSMesa into PNGs.
# OSMesa exports its own GL entry points: link it, not libGL.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
find_package(Threads REQUIRED)

# The core, shared with the tests (they project with the same camera).
add_library(firas_render STATIC camera.c scene.c font.c png.c legend.c)
target_include_directories(firas_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(firas_render PUBLIC firas_model firas_lcmtypes
  PkgConfig::OSMESA PkgConfig::PNG PkgConfig::CJSON m)

# The bench's scenario: bench.json, compiled in (a C array in the build
# tree, rewritten only when the file changes), so that --bench needs no
# path at run time, from the build tree or ./firas bench alike.
set(bench_json ${CMAKE_CURRENT_SOURCE_DIR}/bench.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${bench_json})
file(READ ${bench_json} bench_hex HEX)
string(REGEX REPLACE "(..)" "0x\\1," bench_hex "${bench_hex}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/bench_scenario.h.tmp
  "/* Generated from tools/render/bench.json by CMake. */\n"
  "static const char bench_scenario[] = {${bench_hex} 0};\n")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/bench_scenario.h.tmp
  ${CMAKE_CURRENT_BINARY_DIR}/bench_scenario.h COPYONLY)

add_executable(firas-render main.c cli.c run.c scheduler.c plan_layer.c worker.c video.c bench.c)
target_include_directories(firas-render PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(firas-render PRIVATE firas_render firas_proc Threads::Threads)
install(TARGETS firas-render RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
