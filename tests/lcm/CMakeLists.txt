# LCM: telemetry capture and sinks, UDP multicast between processes, logs replayed by
# lcm-logplayer and decoded in Java, the mocap source and player, and the tools.
if(NOT TARGET mrqp_lcm)  # MRQP_BUILD_LCM=OFF
  return()
endif()
find_package(nlohmann_json 3 REQUIRED)
find_package(Java 11 COMPONENTS Runtime Development REQUIRED)

# The second process of the multicast test.
add_executable(lcm_test_receiver lcm_receiver.cpp)
target_link_libraries(lcm_test_receiver PRIVATE mrqp_lcmtypes mrqp_warnings)

# The Java decoder of telemetry logs, compiled against the generated types.
set(java_classes ${CMAKE_CURRENT_BINARY_DIR}/java)
add_custom_command(
  OUTPUT ${java_classes}/DecodeLog.class
  COMMAND ${CMAKE_COMMAND} -E make_directory ${java_classes}
  COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -cp ${MRQP_LCM_JAR}:${MRQP_LCMTYPES_JAR} -d ${java_classes}
          ${CMAKE_CURRENT_SOURCE_DIR}/DecodeLog.java
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/DecodeLog.java mrqp_lcmtypes_java ${MRQP_LCMTYPES_JAR}
  COMMENT "javac DecodeLog.java"
  VERBATIM)
add_custom_target(lcm_test_java ALL DEPENDS ${java_classes}/DecodeLog.class)

mrqp_add_test(test_lcm test_telemetry.cpp test_log.cpp test_udpm.cpp test_mocap_lcm.cpp test_tools.cpp
              test_log_damage.cpp
              LIBS mrqp_lcm mrqp_test_support mrqp_test_allocations nlohmann_json::nlohmann_json)
target_compile_definitions(test_lcm PRIVATE
  MRQP_LCM_RECEIVER="$<TARGET_FILE:lcm_test_receiver>"
  MRQP_LCM_JAR="${MRQP_LCM_JAR}"
  MRQP_LCMTYPES_JAR="${MRQP_LCMTYPES_JAR}"
  MRQP_JAVA="${Java_JAVA_EXECUTABLE}"
  MRQP_JAVA_TEST_CLASSES="${java_classes}")
# The tests load the plugins from the build tree and run the mrqp command and the receiver.
add_dependencies(test_lcm lcm_test_receiver lcm_test_java mrqp mrqp_plugin_telemetry_lcm mrqp_plugin_mocap_lcm)
foreach(plugin dense_active_set task_com task_posture constraint_dynamics constraint_torque_limits
               constraint_contact constraint_friction_cone constraint_joint_limits)
  if(TARGET mrqp_plugin_${plugin})
    add_dependencies(test_lcm mrqp_plugin_${plugin})
  endif()
endforeach()
# Each test gets 60 s (mrqp_add_test gives 600): this file runs after gtest's discovered
# list and sets the property on every test of test_lcm.
math(EXPR LCM_TEST_TIMEOUT "60 * ${MRQP_TEST_TIMEOUT_SCALE}")
configure_file(ctest_timeouts.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/ctest_timeouts.cmake @ONLY)
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/ctest_timeouts.cmake)

# mrqp run --live against mrqp mocap-play (two processes over UDP multicast).
mrqp_add_test(test_live test_live.cpp LIBS mrqp_lcm nlohmann_json::nlohmann_json)
add_dependencies(test_live mrqp mrqp_plugin_mocap_lcm)
