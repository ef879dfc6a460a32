# mrqp_add_plugin(<name> SOURCES <files...> [LIBRARIES <targets...>] [NO_INSTALL])
#
# Builds one plugin: a shared module named libmrqp_plugin_<name>.so that exports the single
# entry point declared by MRQP_PLUGIN() (include <mrqp/plugin/plugin.hpp>). Symbols keep
# default visibility: plugins are loaded RTLD_LOCAL, so they cannot clash with each other.
# Inside the mrqp tree it lands in the build tree's plugin folder and installs with mrqp.
# Outside it, it installs to ${MRQP_PLUGIN_INSTALL_DIR} (the installed mrqp's plugin folder,
# where mrqp finds it without MRQP_PLUGIN_PATH) unless NO_INSTALL is given.
function(mrqp_add_plugin name)
  cmake_parse_arguments(ARG "NO_INSTALL" "" "SOURCES;LIBRARIES" ${ARGN})
  set(target mrqp_plugin_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  if(TARGET mrqp_core)
    target_link_libraries(${target} PRIVATE mrqp_core mrqp_warnings ${ARG_LIBRARIES})
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${MRQP_PLUGIN_OUTPUT_DIR})
    if(NOT ARG_NO_INSTALL)
      install(TARGETS ${target} LIBRARY DESTINATION ${MRQP_PLUGIN_SUBDIR})
    endif()
    set_property(GLOBAL APPEND PROPERTY MRQP_PLUGIN_TARGETS ${target})
  else()
    # No -march here: mrqp::core carries the Eigen layout definitions that make any -march
    # agree with it, and the loader refuses a plugin that does not (docs/plugins.md).
    target_link_libraries(${target} PRIVATE mrqp::core ${ARG_LIBRARIES})
    if(NOT ARG_NO_INSTALL)
      install(TARGETS ${target} LIBRARY DESTINATION ${MRQP_PLUGIN_INSTALL_DIR})
    endif()
  endif()
  # Installed plugins find libmrqp_core two folders up (<prefix>/lib/mrqp/plugins).
  set_target_properties(${target} PROPERTIES PREFIX "lib" INSTALL_RPATH "$ORIGIN/../..")
endfunction()
