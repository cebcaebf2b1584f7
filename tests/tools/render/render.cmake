# The renderer (tools/render): frames from a fixed log generated at test
# time (never committed as a binary), judged from the PNGs it writes.
add_executable(render_make_log ${CMAKE_CURRENT_LIST_DIR}/render_make_log.c)
target_link_libraries(render_make_log PRIVATE firas_render)

add_executable(test_render ${CMAKE_CURRENT_LIST_DIR}/test_render.c)
target_link_libraries(test_render PRIVATE firas_render firas_log firas_check_main m)
target_compile_definitions(test_render PRIVATE
  FIRAS_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios")
add_test(NAME render.unit COMMAND test_render unit)

set(render_cases ${CMAKE_CURRENT_LIST_DIR}/render_cases.sh)
add_test(NAME render.setup COMMAND ${render_cases} ${CMAKE_BINARY_DIR} setup)
set_tests_properties(render.setup PROPERTIES FIXTURES_SETUP render_logs TIMEOUT 120)
foreach(c twice count pixels fallback mp4 errors)
  add_test(NAME render.${c} COMMAND ${render_cases} ${CMAKE_BINARY_DIR} ${c})
  set_tests_properties(render.${c} PROPERTIES FIXTURES_REQUIRED render_logs TIMEOUT 120)
endforeach()
add_test(NAME render.logplayer
  COMMAND ${FIRAS_NETNS} ${render_cases} ${CMAKE_BINARY_DIR} logplayer)
set_tests_properties(render.logplayer PROPERTIES FIXTURES_REQUIRED render_logs TIMEOUT 120)
add_test(NAME render.bench COMMAND firas-render --bench --frames 5)
set_tests_properties(render.bench PROPERTIES
  PASS_REGULAR_EXPRESSION "frames/s .*PNG encoding [0-9.]+% of the time")
