# The tests mirror the layout: tests/<library or level>/ (tools/ for the
# tools, run/ for whole runs judged from their logs), each folder with a
# .cmake of its own. Scenario files of the tests are in tests/data/.
set(FIRAS_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
# The test programs go to build/tests/bin, out of the user's build/bin
# (which holds only the firas-* tools); ctest finds them by target.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/bin)
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/tests/bin) # also for the clang fuzzer's output
set(FIRAS_NETNS ${CMAKE_SOURCE_DIR}/tools/netns.sh)
# Link a test with these to count the allocations of the code under test.
set(FIRAS_WRAP_ALLOC ${CMAKE_CURRENT_SOURCE_DIR}/alloc_counter.c)
set(FIRAS_WRAP_ALLOC_FLAGS -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)
# The one Check main (check_main.h): a test file defines its cases.
add_library(firas_check_main STATIC check_main.c)
target_include_directories(firas_check_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(firas_check_main PUBLIC PkgConfig::CHECK)

file(GLOB_RECURSE part_tests ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
list(SORT part_tests)
foreach(f ${part_tests})
  include(${f})
endforeach()
