find_package(benchmark REQUIRED)

# mrqp_add_bench(<name> <sources...> [LIBS <targets...>])
function(mrqp_add_bench name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE mrqp_core mrqp_warnings benchmark::benchmark ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE MRQP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             MRQP_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
endfunction()

file(GLOB bench_sources ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  # Simulation and rendering benchmarks need libmrqp_sim (MRQP_BUILD_SIM).
  if(name MATCHES "^bench_(sim|render|run)" AND NOT TARGET mrqp_sim)
    continue()
  endif()
  # A bench_<x>.cmake beside the source may add libraries; otherwise core alone.
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${name}.cmake)
  else()
    mrqp_add_bench(${name} ${src})
  endif()
  # With the tests, every benchmark also runs a few iterations under ctest (bench_support.hpp:
  # smoke mode), so one that crashes or throws fails the test run rather than going unseen.
  # It times nothing: the numbers come from the release build.
  if(MRQP_BUILD_TESTS)
    add_test(NAME BenchSmoke.${name} COMMAND ${name} --benchmark_min_time=0.001)
    set_tests_properties(BenchSmoke.${name} PROPERTIES ENVIRONMENT MRQP_BENCH_SMOKE=1 TIMEOUT 300)
  endif()
endforeach()
