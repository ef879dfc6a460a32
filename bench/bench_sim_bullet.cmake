# Bullet backend benchmarks (included by bench/CMakeLists.txt with ${src} set).
mrqp_add_bench(bench_sim_bullet ${src} LIBS mrqp_sim mrqp_test_support)
