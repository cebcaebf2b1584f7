# Scenario files: the loader's unit tests (one ctest per Check case) and the
# firas-scenario-check command line.
add_executable(test_scenario ${CMAKE_CURRENT_LIST_DIR}/test_scenario.c)
target_link_libraries(test_scenario PRIVATE firas_model firas_check_main m)
target_compile_definitions(test_scenario PRIVATE
  FIRAS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios"
  FIRAS_TEST_DATA_DIR="${FIRAS_TEST_DATA}")
foreach(case shipped values inertia errors)
  add_test(NAME scenario.${case} COMMAND test_scenario ${case})
endforeach()

# sh -c SCRIPT check EXE ARGS...: $1 is the checker, $2... its arguments.
function(firas_scenario_cli_test name script)
  add_test(NAME scenario.${name}
    COMMAND sh -c "${script}" check $<TARGET_FILE:firas-scenario-check> ${ARGN})
endfunction()

set(scn ${PROJECT_SOURCE_DIR}/scenarios)
set(bad ${FIRAS_TEST_DATA}/bad)
firas_scenario_cli_test(cli_good
  "out=$(\"$1\" \"$2\" \"$3\" \"$4\") || exit 1
   printf '%s\\n' \"$out\"
   printf '%s\\n' \"$out\" | grep -qxF \"$2: ok (4 joints, 1 op)\" &&
   printf '%s\\n' \"$out\" | grep -qxF \"$3: ok (3 joints, 1 op)\" &&
   printf '%s\\n' \"$out\" | grep -qxF \"$4: ok (6 joints, 1 op)\""
  ${scn}/theta4.json ${scn}/rotheta2.json ${scn}/ram.json)
firas_scenario_cli_test(cli_bad
  "err=$(\"$1\" \"$2\" 2>&1 >/dev/null)
   rc=$?
   printf '%s\\n' \"$err\"
   [ \"$rc\" -eq 2 ] &&
   printf '%s\\n' \"$err\" | grep -qF \"$2: arm.joints[0].link.mass: expected a number > 0\""
  ${bad}/mass_negative.json)
firas_scenario_cli_test(cli_mixed
  "out=$(\"$1\" \"$2\" \"$3\" 2>/dev/null)
   rc=$?
   printf '%s\\n' \"$out\"
   [ \"$rc\" -eq 2 ] && printf '%s\\n' \"$out\" | grep -qxF \"$3: ok (4 joints, 1 op)\""
  ${bad}/zero_axis.json ${scn}/theta4.json)
firas_scenario_cli_test(cli_usage
  "\"$1\" >/dev/null 2>&1
   [ $? -eq 2 ] || exit 1
   \"$1\" --bogus >/dev/null 2>&1
   [ $? -eq 2 ] || exit 1
   \"$1\" --help | grep -q '^usage: firas-scenario-check'")

# Automatic PSP placement: coverage of every link capsule, tool point, limits.
add_executable(test_psps ${CMAKE_CURRENT_LIST_DIR}/test_psps.c)
target_link_libraries(test_psps PRIVATE firas_model firas_check_main m)
target_compile_definitions(test_psps PRIVATE
  FIRAS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
foreach(case coverage rules)
  add_test(NAME scenario.psps_${case} COMMAND test_psps ${case})
endforeach()

# A start pose inside an obstacle: one line naming initial.q, exit 2.
firas_scenario_cli_test(cli_start_in_obstacle
  "err=$(\"$1\" \"$2\" 2>&1 >/dev/null)
   rc=$?
   printf '%s\\n' \"$err\"
   [ \"$rc\" -eq 2 ] && [ $(printf '%s\\n' \"$err\" | wc -l) -eq 1 ] &&
   printf '%s\\n' \"$err\" | grep -qF \"$2: initial.q: expected a start configuration clear of every object, got link 0 (joint \\\"j1\\\")\""
  ${bad}/initial_in_obstacle.json)

# The evolving world: motions, presence, rigid translation (motion.h) and
# their scenario keys.
add_executable(test_motion ${CMAKE_CURRENT_LIST_DIR}/test_motion.c)
target_link_libraries(test_motion PRIVATE firas_model firas_check_main m)
target_compile_definitions(test_motion PRIVATE
  FIRAS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
add_test(NAME scenario.motion COMMAND test_motion)

# --set KEY=VALUE on a scenario (firas_scenario_override, _load_set), and
# through firas-scenario-check.
add_executable(test_scenario_override ${CMAKE_CURRENT_LIST_DIR}/test_scenario_override.c)
target_link_libraries(test_scenario_override PRIVATE firas_model firas_check_main m)
target_compile_definitions(test_scenario_override PRIVATE
  FIRAS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios"
  FIRAS_TEST_DATA_DIR="${FIRAS_TEST_DATA}")
add_test(NAME scenario.override COMMAND test_scenario_override)
firas_scenario_cli_test(cli_set
  "out=$(\"$1\" --set control.kp=80 --set 'plan[0].goal=[0.6,0,0.4]' --json \"$2\") || exit 1
   printf '%s\\n' \"$out\" | tr -d ' \\t\\n' | grep -qF '\"kp\":[80,80,80]' || exit 1
   printf '%s\\n' \"$out\" | tr -d ' \\t\\n' | grep -qF '\"goal\":[0.6,0,0.4]' || exit 1
   \"$1\" --effective --set=control.xi1=5 \"$2\" | \"$1\" --json - | tr -d ' \\t\\n' | grep -qF '\"xi1\":5,' || exit 1
   err=$(\"$1\" --set 'plan[3].goal=[0,0,1]' \"$2\" 2>&1 >/dev/null)
   rc=$?
   printf '%s\\n' \"$err\"
   [ \"$rc\" -eq 2 ] && [ $(printf '%s\\n' \"$err\" | wc -l) -eq 1 ] &&
   printf '%s\\n' \"$err\" | grep -qF -- '--set plan[3].goal=[0,0,1]: plan has 1 element: no [3]' || exit 1
   err=$(\"$1\" --set control.kp=-1 \"$2\" 2>&1 >/dev/null)
   rc=$?
   printf '%s\\n' \"$err\"
   [ \"$rc\" -eq 2 ] && printf '%s\\n' \"$err\" | grep -qF -- \"$2 with --set control.kp=-1: control.kp: expected\" || exit 1
   \"$1\" --set >/dev/null 2>&1
   [ $? -eq 2 ]"
  ${scn}/theta4.json)

# --effective of a URDF arm: the imported chain, so the text reads anywhere
# (here from stdin, which has no folder to find a relative URDF from).
firas_scenario_cli_test(cli_set_urdf
  "\"$1\" --effective --set control.kp=50 \"$2\" | \"$1\" --json - | tr -d ' \\t\\n' | grep -qF '\"kp\":[50,50,50]'"
  ${scn}/ur5_table.json)
