# libmrqp_run (mrqp::run): the run loop — a scenario loaded from YAML, run in closed loop with
# a simulator in explicit phases, observed by metrics, goals, failure checks, snapshots and
# telemetry (src/observers/, one file each). Used by `mrqp run`, `mrqp render`, the scenario
# tests, and programs of your own (installed and exported).
find_package(nlohmann_json 3 REQUIRED)
add_library(mrqp_run SHARED
  src/run.cpp
  src/sim_mirror.cpp
  src/sim_state_source.cpp
  src/scenario.cpp
  src/scenario_sections.cpp
  src/objects.cpp
  src/goals.cpp
  src/summary.cpp
  src/schema_docs.cpp
  src/sweep.cpp
  src/series.cpp
  src/report/html.cpp
  src/report/svg_plot.cpp
  src/report/run_report.cpp
  src/report/sweep_report.cpp
  src/observers/standard.cpp
  src/observers/object_tracking.cpp
  src/observers/pushes.cpp
  src/observers/grips.cpp
  src/observers/telemetry.cpp
  src/observers/qp_dumps.cpp
  src/observers/torque_peaks.cpp
  src/observers/contact_loads.cpp
  src/observers/task_tracking.cpp
  src/observers/falls.cpp
  src/observers/held_objects.cpp
  src/observers/grasps.cpp
  src/observers/snapshots.cpp
  src/observers/progress.cpp
  src/observers/demonstration.cpp
  src/observers/goals.cpp
  src/observers/report_series.cpp
  src/observers/video.cpp
  src/observers/estimators.cpp)
add_library(mrqp::run ALIAS mrqp_run)
set_target_properties(mrqp_run PROPERTIES EXPORT_NAME run VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})  # as libmrqp_core's
target_include_directories(mrqp_run PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mrqp_run PUBLIC mrqp_core mrqp_sim
                               PRIVATE mrqp_warnings nlohmann_json::nlohmann_json fmt::fmt yaml-cpp)
install(TARGETS mrqp_run EXPORT mrqpTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
