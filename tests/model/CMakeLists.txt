mrqp_add_test(test_dynamics test_dynamics.cpp LIBS mrqp_test_support)
mrqp_add_test(test_model_loading test_model_loading.cpp LIBS mrqp_test_support urdfdom::urdfdom_model)
mrqp_add_test(test_spatial test_spatial.cpp)
