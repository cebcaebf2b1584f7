# lcmtypes/guard.c: the guard in front of lcm-gen's decoders: valid
# messages pass and decode equal, truncations, hostile counts and bad
# strings are refused without allocating or reading past the message, and
# the regression files of tests/data/fuzz/crashes are refused.
add_library(firas_guard_samples STATIC ${CMAKE_CURRENT_LIST_DIR}/guard_samples.c)
target_include_directories(firas_guard_samples PUBLIC ${CMAKE_CURRENT_LIST_DIR})
target_link_libraries(firas_guard_samples PUBLIC firas_lcmtypes)
add_executable(test_guard ${CMAKE_CURRENT_LIST_DIR}/test_guard.c ${FIRAS_WRAP_ALLOC})
target_link_libraries(test_guard PRIVATE firas_guard_samples firas_check_main
  ${FIRAS_WRAP_ALLOC_FLAGS})
target_compile_definitions(test_guard PRIVATE
  FIRAS_FUZZ_CRASHES="${FIRAS_TEST_DATA}/fuzz/crashes")
add_test(NAME guard.decoders COMMAND test_guard)
