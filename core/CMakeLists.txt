# libmrqp_core: model & dynamics, QP core, control (world, contacts, FSM), mocap, plugins, config.
# Layers (each uses only those before it): model -> qp -> control; beside them config, plugin, mocap.
set(MRQP_CORE_SOURCES
  src/error.cpp
  src/config/config.cpp
  src/qp/qp_problem.cpp
  src/plugin/plugin.cpp
  src/plugin/registry.cpp
  src/model/spatial.cpp
  src/model/model.cpp
  src/model/data.cpp
  src/model/kinematics.cpp
  src/model/dynamics.cpp
  src/model/configuration.cpp
  src/model/urdf.cpp
)
find_path(TINYXML_INCLUDE_DIR tinyxml.h REQUIRED)
find_library(TINYXML_LIBRARY tinyxml REQUIRED)
find_library(CONSOLE_BRIDGE_LIBRARY console_bridge REQUIRED)

add_library(mrqp_core SHARED ${MRQP_CORE_SOURCES})
add_library(mrqp::core ALIAS mrqp_core)
set_target_properties(mrqp_core PROPERTIES EXPORT_NAME core OUTPUT_NAME mrqp_core)
target_include_directories(mrqp_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mrqp_core
  PUBLIC Eigen3::Eigen yaml-cpp fmt::fmt
  PRIVATE mrqp_warnings urdfdom::urdfdom_model ${TINYXML_LIBRARY} ${CONSOLE_BRIDGE_LIBRARY}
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
