# A run with and without its video (included by bench/CMakeLists.txt with ${src} set).
mrqp_add_bench(bench_run_video ${src} LIBS mrqp_run)
