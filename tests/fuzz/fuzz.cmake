# tests/fuzz/: the fuzzing of the guarded decoders (issue 10).
# make_inputs wrote tests/data/fuzz/ (the seed corpus and the regression
# files); run it again after a .lcm change: make_inputs tests/data/fuzz.
add_executable(make_inputs ${CMAKE_CURRENT_LIST_DIR}/make_inputs.c)
target_link_libraries(make_inputs PRIVATE firas_guard_samples)

# The regression files and a flood of truncated tasks onto live levels on
# a private bus: nobody dies, execution's memory stays flat, drops logged.
add_executable(bus_inject ${CMAKE_CURRENT_LIST_DIR}/bus_inject.c)
target_link_libraries(bus_inject PRIVATE firas_lcmtypes)
add_test(NAME guard.live_levels COMMAND ${FIRAS_NETNS} bash ${CMAKE_CURRENT_LIST_DIR}/inject.sh
  ${CMAKE_BINARY_DIR}/bin $<TARGET_FILE:bus_inject> ${CMAKE_SOURCE_DIR}/scenarios/theta4.json
  ${FIRAS_TEST_DATA}/fuzz)
set_tests_properties(guard.live_levels PROPERTIES TIMEOUT 120)

# The libFuzzer harness, with clang (-fsanitize=fuzzer,address,undefined),
# beside the gcc build: one binary, tests/bin/fuzz_decode, the type chosen by
# FIRAS_FUZZ_TYPE. On when clang links a fuzzer (Debian: clang,
# libclang-rt-dev); -DFIRAS_FUZZ=OFF turns it off.
option(FIRAS_FUZZ "libFuzzer harnesses of the message decoders (clang)" ON)
find_program(FIRAS_CLANG NAMES clang clang-19 clang-16 clang-14)
set(fuzz_ok FALSE)
if(FIRAS_FUZZ AND FIRAS_CLANG)
  set(probe ${CMAKE_BINARY_DIR}/fuzz_probe)
  file(WRITE ${probe}.c "#include <stddef.h>\n#include <stdint.h>\nint LLVMFuzzerTestOneInput(const uint8_t *d, size_t n) { (void)d; (void)n; return 0; }\n")
  execute_process(COMMAND ${FIRAS_CLANG} -fsanitize=fuzzer,address,undefined ${probe}.c -o ${probe}
    RESULT_VARIABLE probe_rc OUTPUT_QUIET ERROR_QUIET)
  if(probe_rc EQUAL 0)
    set(fuzz_ok TRUE)
  endif()
endif()
if(NOT fuzz_ok)
  message(STATUS "fuzzers: off (no clang that links -fsanitize=fuzzer; Debian: clang libclang-rt-dev)")
  return()
endif()
set(gen_srcs)
set(gen_objs)
set(fuzz_obj_dir ${CMAKE_BINARY_DIR}/fuzz_objs)
foreach(l ${FIRAS_LCM_FILES})
  get_filename_component(t ${l} NAME_WE)
  list(APPEND gen_srcs ${CMAKE_BINARY_DIR}/lcmgen/firas_${t}.c)
  list(APPEND gen_objs ${fuzz_obj_dir}/firas_${t}.o)
endforeach()
set(fuzz_incs -I${CMAKE_SOURCE_DIR}/lcmtypes/include -I${CMAKE_SOURCE_DIR}/lcmtypes
  -I${CMAKE_SOURCE_DIR}/model/include -I${CMAKE_BINARY_DIR}/lcmgen)
foreach(d ${LCM_INCLUDE_DIRS})
  list(APPEND fuzz_incs -I${d})
endforeach()
set(fuzz_flags -std=c11 -g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined
  -fno-sanitize-recover=all)
# lcm-gen's code apart: lcm_coretypes.h memcpy's an empty int8_t array
# into lcm_malloc(0)'s NULL (every ACTION without via-points: formally
# undefined, harmless in glibc), so UBSan's nonnull-attribute check is off
# for it alone; the guard and the harness keep every check.
file(MAKE_DIRECTORY ${fuzz_obj_dir})
add_custom_command(OUTPUT ${gen_objs}
  COMMAND ${FIRAS_CLANG} ${fuzz_flags} -fno-sanitize=nonnull-attribute -Wno-unused-parameter
    ${fuzz_incs} -c ${gen_srcs}
  WORKING_DIRECTORY ${fuzz_obj_dir}
  DEPENDS ${FIRAS_LCM_FILES}
  COMMENT "clang: lcm-gen's code for the fuzzer" VERBATIM)
set(fuzz_bin ${CMAKE_BINARY_DIR}/tests/bin/fuzz_decode)
add_custom_command(OUTPUT ${fuzz_bin}
  COMMAND ${FIRAS_CLANG} ${fuzz_flags} -fsanitize=fuzzer ${fuzz_incs}
    ${CMAKE_CURRENT_LIST_DIR}/fuzz_decode.c ${CMAKE_SOURCE_DIR}/lcmtypes/guard.c ${gen_objs}
    ${LCM_LDFLAGS} -o ${fuzz_bin}
  DEPENDS ${CMAKE_CURRENT_LIST_DIR}/fuzz_decode.c ${CMAKE_SOURCE_DIR}/lcmtypes/guard.c
    ${CMAKE_SOURCE_DIR}/lcmtypes/include/firas/guard.h ${gen_objs}
  COMMENT "clang: fuzz_decode (libFuzzer, ASan, UBSan)" VERBATIM)
add_custom_target(fuzz_decode ALL DEPENDS ${fuzz_bin})
add_dependencies(fuzz_decode firas_lcmtypes)
# Each guarded decoder fuzzed 20 s over its seeds; fails on any finding.
foreach(t exec_task exec_status action action_status scenario_msg arm_state arm_command
    objects world mission_status scenario_request)
  add_test(NAME fuzz.${t} COMMAND sh ${CMAKE_CURRENT_LIST_DIR}/run_fuzz.sh ${fuzz_bin} ${t}
    20 ${FIRAS_TEST_DATA}/fuzz)
  set_tests_properties(fuzz.${t} PROPERTIES TIMEOUT 120)
endforeach()

# The scenario loader's harness (fuzz_scenario.c): the whole of model/
# compiled again with clang and the sanitizers, so that libFuzzer sees the
# loader's coverage, the URDF import and the mesh capsules included.
get_target_property(model_srcs firas_model SOURCES)
get_target_property(model_dir firas_model SOURCE_DIR)
set(scn_obj_dir ${CMAKE_BINARY_DIR}/fuzz_objs/model)
file(MAKE_DIRECTORY ${scn_obj_dir})
set(scn_incs -D_GNU_SOURCE -I${model_dir}/include -I${model_dir})
foreach(d ${CJSON_INCLUDE_DIRS} ${URDFDOM_INCLUDE_DIRS} ${ASSIMP_INCLUDE_DIRS})
  list(APPEND scn_incs -I${d})
endforeach()
get_target_property(eigen_incs Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
foreach(d ${eigen_incs})
  list(APPEND scn_incs -isystem ${d})
endforeach()
set(scn_flags -g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined
  -fno-sanitize-recover=all)
# clang++ beside the clang found (clang-14: clang++-14).
get_filename_component(clang_dir ${FIRAS_CLANG} DIRECTORY)
get_filename_component(clang_name ${FIRAS_CLANG} NAME)
string(REGEX REPLACE "^clang" "clang++" clangxx_name ${clang_name})
set(FIRAS_CLANGXX ${clang_dir}/${clangxx_name})
file(GLOB model_hdrs ${model_dir}/*.h ${model_dir}/*.hpp ${model_dir}/include/firas/*.h)
# One object per source (a build with -j compiles them side by side).
set(scn_objs)
foreach(s ${model_srcs})
  get_filename_component(n ${s} NAME_WE)
  if(s MATCHES "\\.cpp$")
    set(cc ${FIRAS_CLANGXX} -std=c++17)
  else()
    set(cc ${FIRAS_CLANG} -std=c11)
  endif()
  add_custom_command(OUTPUT ${scn_obj_dir}/${n}.o
    COMMAND ${cc} ${scn_flags} ${scn_incs} -c ${model_dir}/${s} -o ${scn_obj_dir}/${n}.o
    DEPENDS ${model_dir}/${s} ${model_hdrs}
    COMMENT "clang: model/${s} for the scenario fuzzer" VERBATIM)
  list(APPEND scn_objs ${scn_obj_dir}/${n}.o)
endforeach()
set(scn_bin ${CMAKE_BINARY_DIR}/tests/bin/fuzz_scenario)
add_custom_command(OUTPUT ${scn_bin}
  COMMAND ${FIRAS_CLANGXX} ${scn_flags} -fsanitize=fuzzer ${scn_incs}
    -x c ${CMAKE_CURRENT_LIST_DIR}/fuzz_scenario.c -x none ${scn_objs}
    ${CJSON_LDFLAGS} ${URDFDOM_LDFLAGS} ${ASSIMP_LDFLAGS} -lm -o ${scn_bin}
  DEPENDS ${CMAKE_CURRENT_LIST_DIR}/fuzz_scenario.c ${scn_objs}
  COMMENT "clang: fuzz_scenario (libFuzzer, ASan, UBSan)" VERBATIM)
add_custom_target(fuzz_scenario ALL DEPENDS ${scn_bin})
add_test(NAME fuzz.scenario COMMAND sh ${CMAKE_CURRENT_LIST_DIR}/run_fuzz_scenario.sh
  ${scn_bin} 20 ${CMAKE_SOURCE_DIR})
set_tests_properties(fuzz.scenario PROPERTIES TIMEOUT 120)
