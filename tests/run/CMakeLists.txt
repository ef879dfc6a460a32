mrqp_add_test(test_runs test_runs.cpp LIBS mrqp_runner mrqp_test_support)
target_compile_definitions(test_runs PRIVATE MRQP_BIN="$<TARGET_FILE:mrqp>")
add_dependencies(test_runs mrqp)
mrqp_add_test(test_box_lift test_box_lift.cpp LIBS mrqp_runner)
