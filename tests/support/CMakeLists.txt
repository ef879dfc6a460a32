# mrqp_test_support: generators and fixtures shared by tests and benchmarks.
file(GLOB support_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mrqp_test_support STATIC ${support_sources} ${CMAKE_CURRENT_SOURCE_DIR}/random_qp.hpp)
target_include_directories(mrqp_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mrqp_test_support PUBLIC mrqp_core PRIVATE mrqp_warnings)
target_compile_definitions(mrqp_test_support PUBLIC
  MRQP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MRQP_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
set_target_properties(mrqp_test_support PROPERTIES LINKER_LANGUAGE CXX)

# mrqp_test_allocations: the allocation counter. It replaces malloc and operator new, so it
# is an object library linked only into the tests that count (an archive member would be
# pulled into any binary that merely calls operator new, benchmarks included).
add_library(mrqp_test_allocations OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/allocations/allocation_counter.cpp)
target_include_directories(mrqp_test_allocations PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/allocations)
target_link_libraries(mrqp_test_allocations PRIVATE mrqp_warnings)
