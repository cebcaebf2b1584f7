cmake_minimum_required(VERSION 3.16)
project(firas VERSION 0.1 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
add_compile_options(-Wall -Wextra)
# POSIX clocks, getopt_long, sigaction in C11 mode.
add_compile_definitions(_GNU_SOURCE)

find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(CHECK REQUIRED IMPORTED_TARGET check)
# libsodium: the MAC of the authenticated mode (--key, lcmtypes/mac.c).
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
# Mesh files (STL, COLLADA) of a URDF's collision geometry (model/mesh_file.c).
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
# URDF files (model/urdf.cpp) and, in the tests, KDL's tree from the same.
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_program(LCM_GEN lcm-gen REQUIRED)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# Where cmake --install puts each part (every target's rule is beside it).
include(GNUInstallDirs)
include(cmake/shared_from_archive.cmake)

enable_testing()
add_subdirectory(lcmtypes)
add_subdirectory(model)
add_subdirectory(plant)
add_subdirectory(execution)
add_subdirectory(strategic)
add_subdirectory(decision)
add_subdirectory(tools)
add_subdirectory(tests)

# The installed package as a whole: find_package(firas), firas.pc, data.
include(cmake/package.cmake)

# Who may use whom (tools/arch/boundaries.cmake, docs/architecture.md).
firas_check_boundaries()
