# libmrqp_core: model & dynamics, QP core, control (world, contacts), the retargeting FSM, mocap,
# plugins, config. Layers (each uses only those before it): model -> qp -> control -> fsm; beside
# them config (with the schemas), plugin, mocap; tasks/ holds the typed task handles.
# The mocap layer's sources are globbed so its files can grow without touching this list.
file(GLOB MRQP_MOCAP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/mocap/*.cpp)
set(MRQP_CORE_SOURCES
  src/error.cpp
  src/config/config.cpp
  src/config/schema.cpp
  src/config/search_path.cpp
  src/qp/qp_problem.cpp
  src/qp/variable_layout.cpp
  src/qp/task.cpp
  src/qp/constraint.cpp
  src/qp/assembler.cpp
  src/qp/qp_file.cpp
  src/plugin/plugin.cpp
  src/plugin/build_facts.cpp
  src/plugin/registry.cpp
  ${MRQP_MOCAP_SOURCES}
  src/model/spatial.cpp
  src/model/model.cpp
  src/model/data.cpp
  src/model/kinematics.cpp
  src/model/dynamics.cpp
  src/model/aba.cpp
  src/model/configuration.cpp
  src/model/urdf.cpp
  src/model/objects.cpp
  src/model/convex_distance.cpp
  src/control/entity.cpp
  src/control/world.cpp
  src/control/equation_of_motion_rows.cpp
  src/control/controller.cpp
  src/control/context.cpp
  src/control/support_polygon.cpp
  src/control/surface_relation.cpp
  src/control/retargeting.cpp
  src/control/object_kind.cpp
  src/control/telemetry.cpp
  # fsm/: the retargeting state machine (Algorithm 1); one file per transition kind.
  src/fsm/fsm_options.cpp
  src/fsm/fsm_context.cpp
  src/fsm/balance.cpp
  src/fsm/link_tracking.cpp
  src/fsm/task_fades.cpp
  src/fsm/event_scheduler.cpp
  src/fsm/transition.cpp
  src/fsm/transitions/approach.cpp
  src/fsm/transitions/make_contact.cpp
  src/fsm/transitions/set_down.cpp
  src/fsm/transitions/break_contact.cpp
  src/fsm/retargeting_fsm.cpp
)
find_path(TINYXML_INCLUDE_DIR tinyxml.h REQUIRED)
find_library(TINYXML_LIBRARY tinyxml REQUIRED)
find_library(CONSOLE_BRIDGE_LIBRARY console_bridge REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(mrqp_core SHARED ${MRQP_CORE_SOURCES})
add_library(mrqp::core ALIAS mrqp_core)
# SONAME libmrqp_core.so.<major>.<minor>: the package promises SameMinorVersion compatibility
# (mrqpConfigVersion.cmake), so 0.1.x releases are interchangeable and 0.2 is not.
set_target_properties(mrqp_core PROPERTIES EXPORT_NAME core OUTPUT_NAME mrqp_core
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
# Eigen lays out fixed-size types (alignas) and picks its heap allocator by the instruction
# set unless these are fixed. Pinned to what x86-64-v3 implies, they make a consumer built for
# any -march (baseline x86-64 included) agree with this library and its plugins, so -march is
# not passed on (MRQP_ARCH stays this build's own choice). The plugin loader checks them
# (mrqp/plugin/build_facts.hpp). docs/plugins.md has the measurements.
target_compile_definitions(mrqp_core PUBLIC EIGEN_MAX_ALIGN_BYTES=32 EIGEN_MAX_STATIC_ALIGN_BYTES=32)
target_include_directories(mrqp_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mrqp_core
  PUBLIC Eigen3::Eigen yaml-cpp fmt::fmt
  PRIVATE mrqp_warnings urdfdom::urdfdom_model nlohmann_json::nlohmann_json ${TINYXML_LIBRARY} ${CONSOLE_BRIDGE_LIBRARY}
          ${CMAKE_DL_LIBS} Threads::Threads)
target_include_directories(mrqp_core PRIVATE ${TINYXML_INCLUDE_DIR})
target_compile_definitions(mrqp_core PRIVATE
  MRQP_PLUGIN_SUBDIR="mrqp/plugins"
  MRQP_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${MRQP_PLUGIN_SUBDIR}"
  TIXML_USE_STL)
# Scenario and model search (src/config/search_path.cpp): the installed share/mrqp relative
# to the installed library, and the source tree for this build tree's library only.
file(RELATIVE_PATH mrqp_data_from_lib ${CMAKE_INSTALL_FULL_LIBDIR} ${CMAKE_INSTALL_FULL_DATADIR}/mrqp)
set_property(SOURCE src/config/search_path.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  MRQP_DATA_DIR_FROM_LIBRARY="${mrqp_data_from_lib}"
  MRQP_BUILD_LIBRARY_DIR="${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}"
  MRQP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

install(TARGETS mrqp_core EXPORT mrqpTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
