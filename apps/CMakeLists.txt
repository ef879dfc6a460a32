# The `mrqp` command: one executable, one source file per subcommand under mrqp/.
find_package(nlohmann_json 3 REQUIRED)
file(GLOB mrqp_app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mrqp/*.cpp)
add_executable(mrqp ${mrqp_app_sources})
target_link_libraries(mrqp PRIVATE mrqp_core mrqp_warnings CLI11::CLI11 nlohmann_json::nlohmann_json
                                   fmt::fmt)
if(TARGET mrqp_sim)
  target_link_libraries(mrqp PRIVATE mrqp_sim)
  target_compile_definitions(mrqp PRIVATE MRQP_HAVE_SIM=1)
endif()
install(TARGETS mrqp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The demonstration generator (writes demos/ from the kinematic human model).
add_subdirectory(mrqp-demo-gen)
