# libmrqp_sim: simulator interface with Bullet and ODE backends, OSMesa offscreen renderer.
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libswscale libavutil)
find_package(PNG REQUIRED)
find_package(assimp REQUIRED)

file(GLOB sim_sources CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/bullet/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/ode/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/render/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/video/*.cpp)
add_library(mrqp_sim SHARED ${sim_sources})
add_library(mrqp::sim ALIAS mrqp_sim)
set_target_properties(mrqp_sim PROPERTIES EXPORT_NAME sim VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})  # as libmrqp_core's
target_include_directories(mrqp_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mrqp_sim
  PUBLIC mrqp_core
  PRIVATE mrqp_warnings PkgConfig::BULLET PkgConfig::ODE PkgConfig::OSMESA PNG::PNG assimp::assimp
          PkgConfig::LIBAV)
install(TARGETS mrqp_sim EXPORT mrqpTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
