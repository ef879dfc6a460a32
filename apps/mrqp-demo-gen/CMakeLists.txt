# mrqp-demo-gen: writes the shipped human demonstrations (demos/*.bvh, their contact events,
# scenes and the BVH mapping) from the kinematic human of libmrqp_core.
add_executable(mrqp-demo-gen main.cpp)
target_link_libraries(mrqp-demo-gen PRIVATE mrqp_core mrqp_warnings CLI11::CLI11 fmt::fmt)
install(TARGETS mrqp-demo-gen RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
