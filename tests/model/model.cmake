# model/: kinematics and dynamics against finite differences, and against
# Orocos KDL as an independent implementation.
add_library(firas_test_fixtures STATIC ${CMAKE_CURRENT_LIST_DIR}/model_fixtures.c)
target_link_libraries(firas_test_fixtures PUBLIC firas_model)
target_compile_definitions(firas_test_fixtures PRIVATE
  FIRAS_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios")
target_include_directories(firas_test_fixtures PUBLIC ${CMAKE_CURRENT_LIST_DIR})

add_executable(test_model ${CMAKE_CURRENT_LIST_DIR}/test_model.c ${FIRAS_WRAP_ALLOC})
target_link_libraries(test_model PRIVATE firas_test_fixtures firas_check_main m
  ${FIRAS_WRAP_ALLOC_FLAGS})
add_test(NAME model.kinematics_dynamics COMMAND test_model)

# The KDL chain is tools/'s firas_kdl (firas-bench times against the same).
add_executable(test_model_kdl ${CMAKE_CURRENT_LIST_DIR}/test_model_kdl.cpp)
target_link_libraries(test_model_kdl PRIVATE firas_test_fixtures firas_kdl
  firas_check_main Eigen3::Eigen)
add_test(NAME model.against_kdl COMMAND test_model_kdl)

# firas_attitude_check: which arms can hold an attitude of the tool frame.
add_executable(test_attitude ${CMAKE_CURRENT_LIST_DIR}/test_attitude.c ${FIRAS_WRAP_ALLOC})
target_link_libraries(test_attitude PRIVATE firas_test_fixtures firas_check_main m
  ${FIRAS_WRAP_ALLOC_FLAGS})
add_test(NAME model.attitude_rank COMMAND test_attitude)

# The URDF import against KDL built from the same URDF through urdfdom, the
# import's errors (tests/data/urdf/), and the self-contained expansion.
add_executable(test_urdf ${CMAKE_CURRENT_LIST_DIR}/test_urdf.cpp)
target_link_libraries(test_urdf PRIVATE firas_model firas_check_main
  PkgConfig::URDFDOM PkgConfig::KDL)
target_compile_definitions(test_urdf PRIVATE
  FIRAS_TEST_DATA_DIR="${FIRAS_TEST_DATA}"
  FIRAS_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/scenarios/robots/example-robot-data/robots")
foreach(case kdl errors self_contained)
  add_test(NAME model.urdf_${case} COMMAND test_urdf ${case})
endforeach()

# package:// through --package-path (before $FIRAS_PACKAGE_PATH, both in the
# order given) and the variable alone; not found: one line naming them all.
add_test(NAME model.urdf_package_path
  COMMAND sh -c "unset FIRAS_PACKAGE_PATH
    err=$(\"$1\" \"$2\" 2>&1) && exit 1
    printf '%s\\n' \"$err\" | grep -qF 'no package path (--package-path, FIRAS_PACKAGE_PATH, arm.package_path)' || exit 1
    err=$(FIRAS_PACKAGE_PATH=/a:/b \"$1\" --package-path /c:/d \"$2\" 2>&1) && exit 1
    printf '%s\\n' \"$err\"
    printf '%s\\n' \"$err\" | grep -qF 'tried /c/example-robot-data, /d/example-robot-data, /a/example-robot-data, /b/example-robot-data' || exit 1
    \"$1\" --package-path /c:\"$3\" \"$2\" || exit 1
    FIRAS_PACKAGE_PATH=\"$3\" \"$1\" \"$2\""
  check $<TARGET_FILE:firas-scenario-check> ${FIRAS_TEST_DATA}/urdf/panda_no_path.json
  ${PROJECT_SOURCE_DIR}/scenarios/robots)

# capsule.h: the capsule around a link's collision geometry, mesh files.
add_executable(test_capsule ${CMAKE_CURRENT_LIST_DIR}/test_capsule.c ${FIRAS_WRAP_ALLOC})
target_link_libraries(test_capsule PRIVATE firas_model firas_check_main m
  ${FIRAS_WRAP_ALLOC_FLAGS})
target_compile_definitions(test_capsule PRIVATE FIRAS_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios")
add_test(NAME model.capsule COMMAND test_capsule)
set_tests_properties(model.capsule PROPERTIES WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
