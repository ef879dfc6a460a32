# Installs this build into a scratch prefix and builds a tiny out-of-tree plugin and program
# against it with find_package(mrqp), then runs the program.
add_test(NAME InstalledPackage.OutOfTreePluginBuildsAndLoads
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(InstalledPackage.OutOfTreePluginBuildsAndLoads PROPERTIES TIMEOUT 600)
