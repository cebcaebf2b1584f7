# lcmtypes/task.c: the EXEC_TASK codec and the field's one check
# (model/field.c): round trip, every bad message, no allocation.
add_executable(test_task ${CMAKE_CURRENT_LIST_DIR}/test_task.c ${FIRAS_WRAP_ALLOC})
target_link_libraries(test_task PRIVATE firas_lcmtypes firas_model firas_check_main m
  ${FIRAS_WRAP_ALLOC_FLAGS})
add_test(NAME task.codec COMMAND test_task)
