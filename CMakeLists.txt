cmake_minimum_required(VERSION 3.25)
project(mrqp VERSION 0.1.0 LANGUAGES CXX C)

# Release by default: the control tick is benchmarked, and a Debug build would mislead.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MRQP_BUILD_TESTS "Build the tests" ON)
option(MRQP_BUILD_BENCH "Build the benchmarks" ON)
option(MRQP_BUILD_SIM "Build the simulation and rendering library (Bullet, ODE, OSMesa)" ON)
option(MRQP_BUILD_LCM "Build the LCM types and plugins" ON)
# Tests run in Release with assertions on: optimized code, but Eigen and our own checks alive.
option(MRQP_ENABLE_ASSERTIONS "Keep assert() and Eigen's checks in optimized builds" OFF)
# AddressSanitizer + UndefinedBehaviorSanitizer over everything built here (scripts/test
# --sanitize). Any UB report aborts the test that hit it, so a report cannot pass unseen.
option(MRQP_SANITIZE "Build with -fsanitize=address,undefined" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(MRQP_ENABLE_ASSERTIONS)
  foreach(cfg RELEASE RELWITHDEBINFO MINSIZEREL)
    string(REPLACE "-DNDEBUG" "" CMAKE_CXX_FLAGS_${cfg} "${CMAKE_CXX_FLAGS_${cfg}}")
    string(REPLACE "-DNDEBUG" "" CMAKE_C_FLAGS_${cfg} "${CMAKE_C_FLAGS_${cfg}}")
  endforeach()
endif()
if(MRQP_SANITIZE)
  # -O1: the sanitized build compiles twice as fast as at -O3, and still runs the suite in minutes.
  string(REPLACE "-O3" "-O1" CMAKE_CXX_FLAGS_RELEASE "${CMAKE_CXX_FLAGS_RELEASE}")
  string(REPLACE "-O3" "-O1" CMAKE_C_FLAGS_RELEASE "${CMAKE_C_FLAGS_RELEASE}")
  set(mrqp_sanitize_flags -fsanitize=address,undefined -fno-sanitize-recover=undefined
                          -fno-omit-frame-pointer)
  add_compile_options(${mrqp_sanitize_flags} -g1)
  add_link_options(${mrqp_sanitize_flags})
  add_compile_definitions(MRQP_SANITIZE=1)
else()
  set(CMAKE_CXX_FLAGS_RELEASE "${CMAKE_CXX_FLAGS_RELEASE} -O3")
endif()

# Instruction set. Eigen's kernels (the sparse solver's supernodes, the dense solver's
# updates, the dynamics) run twice as wide with AVX2 and FMA: the default is x86-64-v3 when
# the compiler builds for it and this machine runs it, else the compiler's baseline. Set
# MRQP_ARCH to another -march value (native, x86-64, ...) or to an empty string. It applies
# to this build only: mrqp::core pins Eigen's layout with compile definitions instead
# (core/CMakeLists.txt), so code that links it may be built for any -march.
if(NOT DEFINED MRQP_ARCH)
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS -march=x86-64-v3)
  check_cxx_source_runs([=[
    #include <immintrin.h>
    int main() {
      volatile double a = 1.5, b = 2.0, c = 0.25;
      __m256d v = _mm256_fmadd_pd(_mm256_set1_pd(a), _mm256_set1_pd(b), _mm256_set1_pd(c));
      return _mm256_cvtsd_f64(v) == 3.25 ? 0 : 1;
    }]=] MRQP_HOST_RUNS_X86_64_V3)
  unset(CMAKE_REQUIRED_FLAGS)
  if(MRQP_HOST_RUNS_X86_64_V3)
    set(arch_default x86-64-v3)
  else()
    set(arch_default "")
  endif()
  set(MRQP_ARCH "${arch_default}" CACHE STRING "-march of the build (empty: compiler default)")
endif()
set(MRQP_ARCH_FLAGS "")
if(MRQP_ARCH)
  set(MRQP_ARCH_FLAGS -march=${MRQP_ARCH})
  add_compile_options(${MRQP_ARCH_FLAGS})
  message(STATUS "mrqp: building for -march=${MRQP_ARCH} (MRQP_ARCH)")
else()
  message(STATUS "mrqp: building for the compiler's default instruction set (MRQP_ARCH is empty)")
endif()

include(GNUInstallDirs)
# Build-tree layout mirrors the install layout so the plugin loader finds plugins next to
# libmrqp_core in both: <prefix>/lib/libmrqp_core.so and <prefix>/lib/mrqp/plugins/*.so.
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(MRQP_PLUGIN_SUBDIR ${CMAKE_INSTALL_LIBDIR}/mrqp/plugins)
set(MRQP_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/${MRQP_PLUGIN_SUBDIR})
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)

add_library(mrqp_warnings INTERFACE)
# GCC 12 reports a false -Wstringop-overflow inside fmt 9's own headers at -O3.
target_compile_options(mrqp_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-missing-field-initializers
                                               -Wno-stringop-overflow)
# With AVX, GCC 12 warns about 4-wide loads from Eigen's 3-vector temporaries on paths of
# fixed-size products that Eigen never takes for them (a known false -Warray-bounds).
if(MRQP_ARCH AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(mrqp_warnings INTERFACE -Wno-array-bounds)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(MrqpPlugin)

add_subdirectory(core)
add_subdirectory(tasks)
add_subdirectory(constraints)
add_subdirectory(solvers)
add_subdirectory(plugins)
if(MRQP_BUILD_SIM)
  add_subdirectory(sim)
endif()
if(MRQP_BUILD_LCM)
  add_subdirectory(lcmtypes)
endif()
if(MRQP_BUILD_SIM)
  add_subdirectory(run)
endif()
add_subdirectory(apps)

# Test support (random QP generators, model fixtures) is shared by tests and benchmarks.
if(MRQP_BUILD_TESTS OR MRQP_BUILD_BENCH)
  add_subdirectory(tests/support)
endif()
if(MRQP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MRQP_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# --- installed CMake package: find_package(mrqp) gives mrqp::core, mrqp::sim, mrqp::lcmtypes,
# mrqp::lcm and mrqp_add_plugin() ---
include(CMakePackageConfigHelpers)
install(EXPORT mrqpTargets NAMESPACE mrqp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mrqp)
set(MRQP_DATA_SUBDIR ${CMAKE_INSTALL_DATADIR}/mrqp)
configure_package_config_file(cmake/mrqpConfig.cmake.in
  ${PROJECT_BINARY_DIR}/mrqpConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mrqp
  PATH_VARS MRQP_PLUGIN_SUBDIR MRQP_DATA_SUBDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/mrqpConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/mrqpConfig.cmake ${PROJECT_BINARY_DIR}/mrqpConfigVersion.cmake
  cmake/MrqpPlugin.cmake cmake/MrqpFindLcm.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mrqp)
# The data `mrqp run NAME` finds (core/src/config/search_path.cpp), in the source tree's
# relative layout: configs refer to ../models/... and ../demos/....
install(DIRECTORY configs demos models DESTINATION ${CMAKE_INSTALL_DATADIR}/mrqp)
