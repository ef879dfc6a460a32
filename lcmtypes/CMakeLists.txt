# LCM message types (package mrqp_lcm, docs/lcm.md) and the code that speaks them.
#   mrqp_lcmtypes        INTERFACE: the C++ headers lcm-gen writes into the build tree, and -llcm
#                        (installed: include/mrqp_lcm/*.hpp; exported as mrqp::lcmtypes)
#   mrqp_lcmtypes_java   ${PROJECT_BINARY_DIR}/share/java/mrqp_lcmtypes.jar, for lcm-spy and Java tools
#   mrqp_lcm             STATIC: telemetry encoding, the sinks, the mocap source and log reading,
#                        shared by the plugins, the mrqp command, tests and benchmarks
#                        (installed, position independent; exported as mrqp::lcm)
find_program(LCM_GEN lcm-gen REQUIRED)
include(MrqpFindLcm)
mrqp_find_lcm(REQUIRED)
find_program(JAVAC javac REQUIRED)
find_program(JAR jar REQUIRED)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java /usr/local/share/java REQUIRED)

file(GLOB MRQP_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
set(cpp_dir ${CMAKE_CURRENT_BINARY_DIR}/cpp)
set(java_dir ${CMAKE_CURRENT_BINARY_DIR}/java)
set(class_dir ${CMAKE_CURRENT_BINARY_DIR}/classes)
set(MRQP_LCMTYPES_JAR ${PROJECT_BINARY_DIR}/share/java/mrqp_lcmtypes.jar)
set(MRQP_LCMTYPES_JAR ${MRQP_LCMTYPES_JAR} PARENT_SCOPE)
set(MRQP_LCM_JAR ${LCM_JAR} PARENT_SCOPE)

# Each file declares one struct named after the file: that gives the generated file names.
set(cpp_headers)
set(java_sources)
foreach(lcm_file ${MRQP_LCM_FILES})
  get_filename_component(type ${lcm_file} NAME_WE)
  list(APPEND cpp_headers ${cpp_dir}/mrqp_lcm/${type}.hpp)
  list(APPEND java_sources ${java_dir}/mrqp_lcm/${type}.java)
endforeach()

add_custom_command(
  OUTPUT ${cpp_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${cpp_dir}
  COMMAND ${LCM_GEN} -x --cpp-std c++11 --cpp-hpath ${cpp_dir} ${MRQP_LCM_FILES}
  DEPENDS ${MRQP_LCM_FILES}
  COMMENT "lcm-gen -x: C++ headers of the mrqp_lcm types"
  VERBATIM)
add_custom_target(mrqp_lcmtypes_cpp DEPENDS ${cpp_headers})

add_library(mrqp_lcmtypes INTERFACE)
add_library(mrqp::lcmtypes ALIAS mrqp_lcmtypes)
set_target_properties(mrqp_lcmtypes PROPERTIES EXPORT_NAME lcmtypes)
# SYSTEM: the generated headers are not warning-clean under -Wall -Wextra -Wpedantic (an
# imported target's headers are system headers for its users anyway).
target_include_directories(mrqp_lcmtypes SYSTEM INTERFACE $<BUILD_INTERFACE:${cpp_dir}>
                                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mrqp_lcmtypes INTERFACE mrqp::liblcm)
add_dependencies(mrqp_lcmtypes mrqp_lcmtypes_cpp)
install(TARGETS mrqp_lcmtypes EXPORT mrqpTargets)
install(FILES ${cpp_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mrqp_lcm)
# The definitions, for other languages' lcm-gen (Python, C) and as the reference of the fields.
install(FILES ${MRQP_LCM_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/mrqp/lcmtypes)

add_custom_command(
  OUTPUT ${MRQP_LCMTYPES_JAR}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${java_dir} ${class_dir}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${java_dir} ${class_dir} ${PROJECT_BINARY_DIR}/share/java
  COMMAND ${LCM_GEN} -j --jpath ${java_dir} ${MRQP_LCM_FILES}
  COMMAND ${JAVAC} -nowarn -cp ${LCM_JAR} -d ${class_dir} ${java_sources}
  COMMAND ${JAR} cf ${MRQP_LCMTYPES_JAR} -C ${class_dir} .
  DEPENDS ${MRQP_LCM_FILES}
  COMMENT "lcm-gen -j, javac, jar: share/java/mrqp_lcmtypes.jar"
  VERBATIM)
add_custom_target(mrqp_lcmtypes_java ALL DEPENDS ${MRQP_LCMTYPES_JAR})
install(FILES ${MRQP_LCMTYPES_JAR} DESTINATION ${CMAKE_INSTALL_DATADIR}/java)
# scripts/lcm-spy as <prefix>/bin/mrqp-lcm-spy: it takes the jar from <bin>/../share/java; with
# other install folders, the installed copy is told where the jar is instead.
file(RELATIVE_PATH spy_jar_dir ${CMAKE_INSTALL_FULL_BINDIR}/.. ${CMAKE_INSTALL_FULL_DATADIR}/java)
file(READ ${PROJECT_SOURCE_DIR}/scripts/lcm-spy spy_script)
string(REPLACE [["$root/share/java/mrqp_lcmtypes.jar"]] "\"\$root/${spy_jar_dir}/mrqp_lcmtypes.jar\""
       spy_script "${spy_script}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/mrqp-lcm-spy "${spy_script}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scripts/lcm-spy)
install(PROGRAMS ${CMAKE_CURRENT_BINARY_DIR}/mrqp-lcm-spy DESTINATION ${CMAKE_INSTALL_BINDIR})

# The definitions compiled into mrqp_lcm, for checking messages before decoding them
# (src/lcm_wire.cpp); editing a .lcm file re-runs CMake, which rewrites them.
set(schemas_inc "static constexpr std::pair<const char*, const char*> kLcmSchemas[] = {\n")
foreach(lcm_file ${MRQP_LCM_FILES})
  get_filename_component(type ${lcm_file} NAME_WE)
  file(READ ${lcm_file} text)
  string(APPEND schemas_inc "  {\"${type}\", R\"mrqp_lcm(${text})mrqp_lcm\"},\n")
endforeach()
string(APPEND schemas_inc "};\n")
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/schemas/lcm_schemas.inc CONTENT "${schemas_inc}"
     @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MRQP_LCM_FILES})

file(GLOB mrqp_lcm_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(mrqp_lcm STATIC ${mrqp_lcm_sources})
target_include_directories(mrqp_lcm PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/schemas)
add_library(mrqp::lcm ALIAS mrqp_lcm)
# Position independent: it is linked into plugins (shared modules), in the tree and out of it.
set_target_properties(mrqp_lcm PROPERTIES EXPORT_NAME lcm POSITION_INDEPENDENT_CODE ON)
target_include_directories(mrqp_lcm PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# mrqp_warnings only while building it: a static library's private links are exported too.
target_link_libraries(mrqp_lcm PUBLIC mrqp_core mrqp_lcmtypes Threads::Threads
                               PRIVATE $<BUILD_INTERFACE:mrqp_warnings>)
install(TARGETS mrqp_lcm EXPORT mrqpTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
