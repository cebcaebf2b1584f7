# Every part adds its tests in a tests/<part>.cmake of its own.
set(FIRAS_NETNS ${CMAKE_SOURCE_DIR}/tools/netns.sh)
file(GLOB part_tests ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
list(SORT part_tests)
foreach(f ${part_tests})
  include(${f})
endforeach()
