mrqp_add_bench(bench_tick ${src} LIBS mrqp_test_support)
# The scenes load every plugin from the build tree at run time: build them with the bench,
# or a stale plugin built against an older core is loaded (it crashed in a constructor).
get_property(mrqp_plugin_targets GLOBAL PROPERTY MRQP_PLUGIN_TARGETS)
add_dependencies(bench_tick ${mrqp_plugin_targets})
