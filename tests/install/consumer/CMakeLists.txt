# An out-of-tree project using an installed mrqp: one plugin and one program.
cmake_minimum_required(VERSION 3.25)
project(mrqp_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(mrqp 0.1 REQUIRED)
# The README's two lines: the plugin, installed into the installed mrqp's plugin folder.
mrqp_add_plugin(consumer_hello SOURCES hello_plugin.cpp)
set_target_properties(mrqp_plugin_consumer_hello PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
get_filename_component(mrqp_prefix "${mrqp_DIR}/../../.." ABSOLUTE)
string(FIND "${MRQP_PLUGIN_INSTALL_DIR}" "${mrqp_prefix}/" at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "MRQP_PLUGIN_INSTALL_DIR '${MRQP_PLUGIN_INSTALL_DIR}' is not under the "
                      "prefix of the mrqp found (${mrqp_prefix})")
endif()
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE mrqp::core)
set_target_properties(consumer PROPERTIES BUILD_RPATH "${mrqp_DIR}/../..")
