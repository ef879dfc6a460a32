mrqp_add_test(test_ode test_ode.cpp LIBS mrqp_sim mrqp_test_support)
mrqp_add_test(test_bullet test_bullet.cpp LIBS mrqp_sim mrqp_test_support)
mrqp_add_test(test_sim_options test_sim_options.cpp LIBS mrqp_sim mrqp_test_support)
