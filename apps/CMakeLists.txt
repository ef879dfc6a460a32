# The `mrqp` command: one executable, one source file per subcommand under mrqp/.
find_package(nlohmann_json 3 REQUIRED)
file(GLOB mrqp_app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mrqp/*.cpp)
if(NOT TARGET mrqp_run)
  # Without the simulator there is nothing to run or render.
  list(FILTER mrqp_app_sources EXCLUDE REGEX "cmd_(run|render|schema|sweep)\\.cpp$")
endif()
add_executable(mrqp ${mrqp_app_sources})
target_link_libraries(mrqp PRIVATE mrqp_core mrqp_warnings CLI11::CLI11 nlohmann_json::nlohmann_json
                                   fmt::fmt)
if(TARGET mrqp_run)
  target_link_libraries(mrqp PRIVATE mrqp_run)
  target_compile_definitions(mrqp PRIVATE MRQP_HAVE_SIM=1)  # mrqp model --propose-surfaces
endif()
# LCM: mocap-play, inspect and plot (cmd_*.cpp compile to nothing without MRQP_HAVE_LCM).
if(TARGET mrqp_lcm)
  target_link_libraries(mrqp PRIVATE mrqp_lcm)
  target_compile_definitions(mrqp PRIVATE MRQP_HAVE_LCM=1)
  install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/plot_signals.py DESTINATION ${CMAKE_INSTALL_DATADIR}/mrqp)
endif()
# Helper scripts the command runs (plots), found beside it in the tree or in share/mrqp.
target_compile_definitions(mrqp PRIVATE MRQP_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/plot_sweep.py DESTINATION ${CMAKE_INSTALL_DATADIR}/mrqp)
install(TARGETS mrqp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The demonstration generator (writes demos/ from the kinematic human model).
add_subdirectory(mrqp-demo-gen)
