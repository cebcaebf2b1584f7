# The installed copy (issue 12): cmake --install into a temporary prefix, a
# program of another project built against it with find_package(firas) and
# with pkg-config, its output against the same program built in this tree.
add_executable(test_install_consumer ${CMAKE_CURRENT_LIST_DIR}/consumer/consumer.c)
target_link_libraries(test_install_consumer PRIVATE firas_lcmtypes firas_model)
# Installed, lcm-gen's headers are <firas/firas_*_t.h>; here they are in
# build/lcmgen: the same name through a link.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/tests/install_include)
file(CREATE_LINK ${CMAKE_BINARY_DIR}/lcmgen ${CMAKE_BINARY_DIR}/tests/install_include/firas SYMBOLIC)
target_include_directories(test_install_consumer PRIVATE ${CMAKE_BINARY_DIR}/tests/install_include)
add_test(NAME install.out_of_tree
  COMMAND ${CMAKE_CURRENT_LIST_DIR}/test_install.sh ${CMAKE_BINARY_DIR}
          $<TARGET_FILE:test_install_consumer>)
set_tests_properties(install.out_of_tree PROPERTIES TIMEOUT 300)
