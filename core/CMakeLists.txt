# libmrqp_core: model & dynamics, QP core, control (world, contacts, FSM), mocap, plugins, config.
# Layers (each uses only those before it): model -> qp -> control; beside them config, plugin, mocap.
# The mocap layer's sources are globbed so its files can grow without touching this list.
file(GLOB MRQP_MOCAP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/mocap/*.cpp)
set(MRQP_CORE_SOURCES
  src/error.cpp
  src/config/config.cpp
  src/qp/qp_problem.cpp
  src/qp/variable_layout.cpp
  src/qp/task.cpp
  src/qp/constraint.cpp
  src/qp/assembler.cpp
  src/qp/qp_file.cpp
  src/plugin/plugin.cpp
  src/plugin/registry.cpp
  ${MRQP_MOCAP_SOURCES}
  src/model/spatial.cpp
  src/model/model.cpp
  src/model/data.cpp
  src/model/kinematics.cpp
  src/model/dynamics.cpp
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
  src/control/contact_fsm.cpp
  src/control/telemetry.cpp
)
find_path(TINYXML_INCLUDE_DIR tinyxml.h REQUIRED)
find_library(TINYXML_LIBRARY tinyxml REQUIRED)
find_library(CONSOLE_BRIDGE_LIBRARY console_bridge REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(mrqp_core SHARED ${MRQP_CORE_SOURCES})
add_library(mrqp::core ALIAS mrqp_core)
set_target_properties(mrqp_core PROPERTIES EXPORT_NAME core OUTPUT_NAME mrqp_core)
target_compile_options(mrqp_core PUBLIC ${MRQP_ARCH_FLAGS})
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
  MRQP_SOURCE_MODEL_DIR="${PROJECT_SOURCE_DIR}/models"
  MRQP_INSTALL_MODEL_DIR="${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/mrqp/models"
  TIXML_USE_STL)

install(TARGETS mrqp_core EXPORT mrqpTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
