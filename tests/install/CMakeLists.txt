# Installs this build into a scratch prefix, builds a tiny out-of-tree plugin and programs
# against it with find_package(mrqp) for baseline x86-64 and runs them, then runs the
# installed `mrqp run stand` by name from outside the source tree (run_consumer.cmake).
add_test(NAME InstalledPackage.OutOfTreePluginBuildsAndLoads
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DTREE_DIR=${PROJECT_SOURCE_DIR}
    -DHAVE_SIM=$<TARGET_EXISTS:mrqp_sim>
    -DHAVE_LCM=$<TARGET_EXISTS:mrqp_lcm>
    -DSANITIZE=${MRQP_SANITIZE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(InstalledPackage.OutOfTreePluginBuildsAndLoads PROPERTIES TIMEOUT ${MRQP_TEST_TIMEOUT})
