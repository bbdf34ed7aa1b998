# Installs this build into a scratch prefix and builds a tiny downstream project against it with
# find_package(dep): proves the exported package works from an install.
add_test(NAME install.find_package_downstream
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/downstream
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test
    -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_install_test.cmake)
set_tests_properties(install.find_package_downstream PROPERTIES LABELS "install" TIMEOUT 600)
