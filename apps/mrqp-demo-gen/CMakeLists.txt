# mrqp_demo_gen: the demonstration generators (the scripted demonstrations and the kinematic
# human that poses them), kept out of libmrqp_core because nothing at run time generates a
# demonstration. Used by mrqp-demo-gen, the synthetic mocap source plugin and the tests.
# Static, so the plugin that links it carries it and no library is installed for it.
add_library(mrqp_demo_gen STATIC src/human_poser.cpp src/track.cpp src/demonstrations.cpp)
target_include_directories(mrqp_demo_gen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mrqp_demo_gen PUBLIC mrqp_core PRIVATE mrqp_warnings fmt::fmt)

# mrqp-demo-gen: writes the shipped human demonstrations (demos/*.bvh, their contact events,
# scenes and the BVH mapping) from mrqp_demo_gen.
add_executable(mrqp-demo-gen main.cpp)
target_link_libraries(mrqp-demo-gen PRIVATE mrqp_demo_gen mrqp_core mrqp_warnings CLI11::CLI11
                                            fmt::fmt)
install(TARGETS mrqp-demo-gen RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
