# An out-of-tree project using an installed mrqp: a solver, a task type and an object kind as
# plugins, a program loading them, and, when mrqp has LCM, programs decoding mrqp's messages
# (a run's transition records among them). The test builds it for baseline x86-64
# (CMAKE_CXX_FLAGS=-march=x86-64), whatever -march the installed mrqp was built for.
cmake_minimum_required(VERSION 3.25)
project(mrqp_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
# The README's two lines: the plugin, installed into the installed mrqp's plugin folder.
find_package(mrqp 0.1 REQUIRED)
mrqp_add_plugin(consumer_hello SOURCES hello_plugin.cpp)
set_target_properties(mrqp_plugin_consumer_hello PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
get_filename_component(mrqp_prefix "${mrqp_DIR}/../../.." ABSOLUTE)
string(FIND "${MRQP_PLUGIN_INSTALL_DIR}" "${mrqp_prefix}/" at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "MRQP_PLUGIN_INSTALL_DIR '${MRQP_PLUGIN_INSTALL_DIR}' is not under the "
                      "prefix of the mrqp found (${mrqp_prefix})")
endif()
# A plugin left out of the install: NO_INSTALL.
mrqp_add_plugin(consumer_uninstalled SOURCES hello_plugin.cpp NO_INSTALL)
target_compile_definitions(mrqp_plugin_consumer_uninstalled PRIVATE HELLO_NAME="consumer_uninstalled")
set_target_properties(mrqp_plugin_consumer_uninstalled PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/uninstalled)

# A new task type and a new object kind: one source file and one line each.
mrqp_add_plugin(consumer_joint_task SOURCES joint_task.cpp)
mrqp_add_plugin(consumer_crate_kind SOURCES crate_kind.cpp)

add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE mrqp::core)

if(MRQP_HAVE_LCM)
  # Decoding mrqp's messages needs only the generated headers and liblcm.
  add_executable(consumer_lcm_messages lcm_messages.cpp)
  target_link_libraries(consumer_lcm_messages PRIVATE mrqp::lcmtypes)
  # mrqp's own log reader, from the static mrqp_lcm library.
  add_executable(consumer_lcm_log lcm_log.cpp)
  target_link_libraries(consumer_lcm_log PRIVATE mrqp::lcm)
  # The state machine's transition records of a run's log.
  add_executable(consumer_transitions transitions.cpp)
  target_link_libraries(consumer_transitions PRIVATE mrqp::lcmtypes)
endif()
