mrqp_add_test(test_mocap test_mocap.cpp test_bvh.cpp test_mvnx.cpp test_demos.cpp
              test_contact_events.cpp test_event_detector.cpp test_recordings.cpp LIBS mrqp_test_support
              mrqp_test_allocations mrqp_demo_gen)
target_compile_definitions(test_mocap PRIVATE
  MRQP_MOCAP_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
# The plugin tests load the mocap source plugins from the build tree.
add_dependencies(test_mocap mrqp_plugin_mocap_bvh mrqp_plugin_mocap_mvnx mrqp_plugin_mocap_synthetic
                 mrqp_plugin_event_detector)
