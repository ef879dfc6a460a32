# Test plugins, each in a folder of its own so a test can put exactly one on the search path.
function(mrqp_test_plugin name dir)
  add_library(mrqp_plugin_${name} MODULE ${ARGN})
  target_link_libraries(mrqp_plugin_${name} PRIVATE mrqp_core)
  set_target_properties(mrqp_plugin_${name} PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/${dir})
  add_dependencies(test_plugins mrqp_plugin_${name})
endfunction()

mrqp_add_test(test_plugins test_plugins.cpp)
target_compile_definitions(test_plugins PRIVATE TEST_PLUGIN_DIR="${CMAKE_CURRENT_BINARY_DIR}")
mrqp_test_plugin(test_good good test_good_plugin.cpp)
mrqp_test_plugin(test_dup dup test_dup_plugin.cpp)
mrqp_test_plugin(test_abi abi test_abi_plugin.cpp)
mrqp_test_plugin(test_notplugin notplugin test_not_a_plugin.cpp)
mrqp_test_plugin(test_layout layout test_layout_plugin.cpp)
mrqp_test_plugin(test_heap heap test_heap_plugin.cpp)
mrqp_test_plugin(test_nullreg nullreg test_nullreg_plugin.cpp)
mrqp_test_plugin(test_throw throw test_throw_plugin.cpp)
