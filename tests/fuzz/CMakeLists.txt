# Mutated inputs through every reader of user files (corpus/README.md).
if(NOT TARGET mrqp_run OR NOT TARGET mrqp_lcm)
  return()
endif()
mrqp_add_test(test_fuzz test_fuzz.cpp LIBS mrqp_run mrqp_lcm)
