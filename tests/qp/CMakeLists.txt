# QP solver tests.
mrqp_add_test(test_dense_active_set test_dense_active_set.cpp
  LIBS mrqp_solver_dense_active_set_impl mrqp_test_support mrqp_test_allocations)
# The plugin test loads the module from the build tree.
add_dependencies(test_dense_active_set mrqp_plugin_dense_active_set)
mrqp_add_test(test_sparse_qp test_sparse_qp.cpp LIBS mrqp_solver_sparse_impl mrqp_test_support
              mrqp_test_allocations)
# The sparse solver against the dense one on the controller's own multi-robot QPs.
mrqp_add_test(test_sparse_controller_qps test_sparse_controller_qps.cpp
              LIBS mrqp_solver_sparse_impl mrqp_solver_dense_active_set_impl mrqp_test_support)
