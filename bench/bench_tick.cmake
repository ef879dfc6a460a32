mrqp_add_bench(bench_tick ${src} LIBS mrqp_test_support)
