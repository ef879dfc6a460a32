# Dense dual active-set QP solver: a static library (also used directly by tests and
# benchmarks) and the plugin module that registers it as "dense-active-set".
add_library(mrqp_solver_dense_active_set_impl STATIC dense_active_set.cpp)
target_include_directories(mrqp_solver_dense_active_set_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mrqp_solver_dense_active_set_impl PUBLIC mrqp_core PRIVATE mrqp_warnings)

mrqp_add_plugin(dense_active_set SOURCES plugin.cpp LIBRARIES mrqp_solver_dense_active_set_impl)
