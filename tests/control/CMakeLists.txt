mrqp_add_test(test_support_polygon test_support_polygon.cpp)
mrqp_add_test(test_contact_anchor test_contact_anchor.cpp)
mrqp_add_test(test_object_inertia_estimator test_object_inertia_estimator.cpp LIBS mrqp_test_support
              mrqp_test_allocations)
mrqp_add_test(test_contact_ramps test_contact_ramps.cpp LIBS mrqp_test_support)
