mrqp_add_test(test_schema test_schema.cpp)
mrqp_add_test(test_search_path test_search_path.cpp)
