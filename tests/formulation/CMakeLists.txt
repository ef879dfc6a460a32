mrqp_add_test(test_formulation test_formulation.cpp LIBS mrqp_test_support)
mrqp_add_test(test_plugins_yaml test_plugins_yaml.cpp LIBS mrqp_test_support)
mrqp_add_test(test_qp_core test_qp_core.cpp LIBS mrqp_test_support)
mrqp_add_test(test_tick_allocations test_tick_allocations.cpp LIBS mrqp_test_support
              mrqp_test_allocations)
