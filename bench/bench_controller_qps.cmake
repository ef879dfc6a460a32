# The dense and sparse solvers on the controller's own QP sequences (included by
# bench/CMakeLists.txt with ${src} set).
mrqp_add_bench(bench_controller_qps ${src} LIBS mrqp_solver_dense_active_set_impl
               mrqp_solver_sparse_impl mrqp_test_support)
