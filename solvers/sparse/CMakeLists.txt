# The `sparse` QP solver: OSQP-style ADMM with polishing on a supernodal LDLᵀ (SuiteSparse
# AMD ordering and LDL's elimination tree, Eigen dense kernels).
# SuiteSparse 5.x ships neither a CMake config nor a pkg-config file on Debian.
find_path(MRQP_SUITESPARSE_INCLUDE_DIR ldl.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(MRQP_LDL_LIBRARY ldl REQUIRED)
find_library(MRQP_AMD_LIBRARY amd REQUIRED)
find_library(MRQP_SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)

add_library(mrqp_solver_sparse_impl STATIC
  sparse_qp.cpp polish.cpp interior_point.cpp sparse_data.cpp kkt_system.cpp ldl_factor.cpp)
target_include_directories(mrqp_solver_sparse_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(mrqp_solver_sparse_impl SYSTEM PRIVATE ${MRQP_SUITESPARSE_INCLUDE_DIR})
target_link_libraries(mrqp_solver_sparse_impl
  PUBLIC mrqp_core
  PRIVATE mrqp_warnings ${MRQP_LDL_LIBRARY} ${MRQP_AMD_LIBRARY} ${MRQP_SUITESPARSECONFIG_LIBRARY})

mrqp_add_plugin(sparse SOURCES plugin.cpp LIBRARIES mrqp_solver_sparse_impl)
