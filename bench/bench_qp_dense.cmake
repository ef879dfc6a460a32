# Dense active-set QP solver benchmarks (included by bench/CMakeLists.txt with ${src} set).
mrqp_add_bench(bench_qp_dense ${src} LIBS mrqp_solver_dense_active_set_impl mrqp_test_support)
