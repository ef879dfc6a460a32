mrqp_add_test(test_schema test_schema.cpp)
