# Offscreen renderer frame time (included by bench/CMakeLists.txt with ${src} set).
mrqp_add_bench(bench_render ${src} LIBS mrqp_sim mrqp_test_support)
