# Included by ctest after the tests gtest_discover_tests found in test_lcm: 60 s each.
if(DEFINED test_lcm_TESTS)
  set_tests_properties(${test_lcm_TESTS} PROPERTIES TIMEOUT 60)
endif()
