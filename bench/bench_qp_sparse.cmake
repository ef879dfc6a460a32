# The sparse QP solver; with the dense active-set solver beside it when that one is built,
# so both run on the same problems in one binary.
set(bench_qp_sparse_libs mrqp_solver_sparse_impl mrqp_test_support)
if(TARGET mrqp_solver_dense_active_set_impl)
  list(APPEND bench_qp_sparse_libs mrqp_solver_dense_active_set_impl)
endif()
mrqp_add_bench(bench_qp_sparse ${src} LIBS ${bench_qp_sparse_libs})
if(TARGET mrqp_solver_dense_active_set_impl)
  target_compile_definitions(bench_qp_sparse PRIVATE MRQP_BENCH_WITH_DENSE=1)
endif()
