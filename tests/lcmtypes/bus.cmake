# lcmtypes/: the no-allocation decoders against lcm-gen's own decode on
# random messages, truncated and garbled buffers; the process skeleton's
# flag table, channels, state names, exit codes and drop-log rule.
add_executable(test_bus ${CMAKE_CURRENT_LIST_DIR}/test_bus.c ${FIRAS_WRAP_ALLOC})
target_link_libraries(test_bus PRIVATE firas_proc firas_check_main m
  ${FIRAS_WRAP_ALLOC_FLAGS})
add_test(NAME bus.decoders_and_skeleton COMMAND test_bus)

# The skeleton's real-time hygiene (firas_proc_realtime): applied, refused
# (one warning line), stderr through the off-tick ring without allocating.
add_executable(test_realtime_prog ${CMAKE_CURRENT_LIST_DIR}/realtime_prog.c)
target_link_libraries(test_realtime_prog PRIVATE firas_proc)
add_test(NAME bus.realtime COMMAND sh ${CMAKE_CURRENT_LIST_DIR}/realtime.sh
  $<TARGET_FILE:test_realtime_prog>)

# The authenticated mode (firas/mac.h): sign / verify (one byte changed, a
# cut or missing trailer, another channel, run id or key refused), the key
# file's checks, --key through the skeleton; prints the MAC's cost.
add_executable(test_mac ${CMAKE_CURRENT_LIST_DIR}/test_mac.c)
target_link_libraries(test_mac PRIVATE firas_proc firas_check_main)
add_test(NAME bus.mac COMMAND test_mac)
