# model/world: primitives (envelope f, true distance, influence f0), objects
# with voids, meshes. One binary, one ctest entry per Check suite.
add_executable(test_world ${CMAKE_CURRENT_LIST_DIR}/test_world.c ${FIRAS_WRAP_ALLOC})
target_link_libraries(test_world PRIVATE firas_model firas_check_main m
  ${FIRAS_WRAP_ALLOC_FLAGS})
foreach(suite envelope distance distance_exact distance_iterative influence mesh
        object robust robust_args)
  add_test(NAME world.${suite} COMMAND test_world)
  set_tests_properties(world.${suite} PROPERTIES ENVIRONMENT "CK_RUN_SUITE=${suite}")
endforeach()
