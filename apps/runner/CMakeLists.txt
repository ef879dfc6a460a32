# mrqp_runner: scenarios from YAML run in closed loop with a simulator (used by `mrqp run`,
# `mrqp render` and the scenario tests).
add_library(mrqp_runner STATIC src/scenario.cpp src/runner.cpp)
target_include_directories(mrqp_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mrqp_runner PUBLIC mrqp_core mrqp_sim PRIVATE mrqp_warnings nlohmann_json::nlohmann_json fmt::fmt)
