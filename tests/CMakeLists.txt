find_package(GTest REQUIRED)
include(GoogleTest)

# mrqp_add_test(<name> <sources...> [LIBS <targets...>]): one gtest executable, registered
# test by test so ctest reports each and runs them in parallel.
# The sanitized build runs several times slower: its tests get five times the time.
if(MRQP_SANITIZE)
  set(MRQP_TEST_TIMEOUT_SCALE 5)
else()
  set(MRQP_TEST_TIMEOUT_SCALE 1)
endif()
math(EXPR MRQP_TEST_TIMEOUT "600 * ${MRQP_TEST_TIMEOUT_SCALE}")

function(mrqp_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE mrqp_core mrqp_warnings GTest::gtest_main GTest::gmock
                                        ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE
    MRQP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MRQP_BINARY_DIR="${PROJECT_BINARY_DIR}"
    MRQP_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${MRQP_TEST_TIMEOUT})
endfunction()

# Developers may leave out folders under construction: -DMRQP_SKIP_TEST_DIRS="qp;sim".
set(MRQP_SKIP_TEST_DIRS "" CACHE STRING "Test folders not to build (development aid)")
file(GLOB test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${test_dirs})
  get_filename_component(dir_name ${dir} NAME)
  if(dir_name IN_LIST MRQP_SKIP_TEST_DIRS)
    continue()
  endif()
  if(dir_name MATCHES "^(sim|render|run|report)$" AND NOT TARGET mrqp_sim)
    continue()
  endif()
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT dir MATCHES "/support$")
    add_subdirectory(${dir})
  endif()
endforeach()
