# firas-render (issue 4): the scene off-screen with OSMesa into PNGs.
# OSMesa exports its own GL entry points: link it, not libGL.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
find_package(Threads REQUIRED)

# The core, shared with the tests (they project with the same camera).
add_library(firas_render STATIC camera.c scene.c font.c png.c)
target_include_directories(firas_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(firas_render PUBLIC firas_model firas_lcmtypes
  PkgConfig::OSMESA PkgConfig::PNG PkgConfig::CJSON m)

add_executable(firas-render main.c)
target_link_libraries(firas-render PRIVATE firas_render Threads::Threads)
