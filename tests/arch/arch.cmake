# The boundary check (tools/arch/boundaries.cmake) passes on the tree (every
# configure runs it) and fails on each kind of deliberate violation.
foreach(kind link include relative)
  add_test(NAME arch.boundary_violation_${kind}
    COMMAND ${CMAKE_COMMAND} -S ${CMAKE_SOURCE_DIR}
      -B ${CMAKE_BINARY_DIR}/arch_violation_${kind}
      -DFIRAS_BOUNDARY_VIOLATION=${kind})
  set_tests_properties(arch.boundary_violation_${kind} PROPERTIES
    PASS_REGULAR_EXPRESSION "firas boundary check failed.*firas-boundary-violation \\(tools\\)")
endforeach()
