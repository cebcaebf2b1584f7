# The Java types jar for lcm-spy (and any Java LCM tool): lcm-gen -j, then
# javac against lcm.jar, into ${CMAKE_BINARY_DIR}/lcmtypes/firas_lcmtypes.jar.
# Optional: built only when a JDK and lcm.jar are there (Debian: packages
# default-jdk-headless and liblcm-java); else one configure message.
# `./firas spy` runs lcm-spy with it (see README.md).
include_guard(GLOBAL)
set(firas_jar_lcm_dir ${CMAKE_CURRENT_LIST_DIR})
find_package(Java COMPONENTS Development QUIET)
pkg_get_variable(firas_lcm_java_classpath lcm-java classpath)
find_file(LCM_JAR lcm.jar
  HINTS ${firas_lcm_java_classpath} /usr/share/java /usr/local/share/java
  DOC "lcm.jar, LCM's Java library (for the lcm-spy types jar)")
if(Java_JAVAC_EXECUTABLE AND Java_JAR_EXECUTABLE AND LCM_JAR)
  set(jar_dir ${CMAKE_BINARY_DIR}/lcmtypes)
  set(FIRAS_LCMTYPES_JAR ${jar_dir}/firas_lcmtypes.jar)
  set(jar_lcm_files)
  set(jar_java_files)
  foreach(t arm_state_t arm_command_t exec_task_t exec_status_t primitive_msg_t
            object_msg_t psp_t scenario_msg_t)
    list(APPEND jar_lcm_files ${firas_jar_lcm_dir}/${t}.lcm)
    list(APPEND jar_java_files ${jar_dir}/java/firas/${t}.java)
  endforeach()
  add_custom_command(
    OUTPUT ${FIRAS_LCMTYPES_JAR}
    COMMAND ${CMAKE_COMMAND} -E remove_directory ${jar_dir}/java
    COMMAND ${CMAKE_COMMAND} -E remove_directory ${jar_dir}/classes
    COMMAND ${CMAKE_COMMAND} -E make_directory ${jar_dir}/java ${jar_dir}/classes
    COMMAND ${LCM_GEN} -j --jpath ${jar_dir}/java ${jar_lcm_files}
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -cp ${LCM_JAR} -d ${jar_dir}/classes
            ${jar_java_files}
    COMMAND ${Java_JAR_EXECUTABLE} cf ${FIRAS_LCMTYPES_JAR} -C ${jar_dir}/classes .
    DEPENDS ${jar_lcm_files}
    COMMENT "lcm-gen -j + javac: firas_lcmtypes.jar for lcm-spy"
    VERBATIM)
  add_custom_target(firas_lcmtypes_jar ALL DEPENDS ${FIRAS_LCMTYPES_JAR})
  install(FILES ${FIRAS_LCMTYPES_JAR} DESTINATION ${CMAKE_INSTALL_DATADIR}/java)
else()
  message(STATUS "firas: no JDK or no lcm.jar (Debian: default-jdk-headless, liblcm-java): "
                 "firas_lcmtypes.jar for lcm-spy is not built")
endif()
