# lcmtypes/action.c: the ACTION codec: every op kind round-trips through
# the wire bit for bit, every bad message rejected with its reason, hostile
# counts judged before any array is read, no allocation.
add_executable(test_action ${CMAKE_CURRENT_LIST_DIR}/test_action.c ${FIRAS_WRAP_ALLOC})
target_link_libraries(test_action PRIVATE firas_lcmtypes firas_model firas_check_main m
  ${FIRAS_WRAP_ALLOC_FLAGS})
target_compile_definitions(test_action PRIVATE FIRAS_TEST_DATA_DIR="${FIRAS_TEST_DATA}")
add_test(NAME action.codec COMMAND test_action)
