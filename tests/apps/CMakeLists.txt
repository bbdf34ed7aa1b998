dep_add_test(test_session_core SOURCES test_coverage.cc test_outputs.cc LIBS dep::session)
dep_add_test(test_cli SOURCES test_cli.cc LIBS dep::core nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE DEP_CLI_PATH="$<TARGET_FILE:dep>"
  DEP_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(test_cli dep)
dep_add_test(test_cli_explore SOURCES test_cli_explore.cc LIBS dep::core nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli_explore PRIVATE DEP_CLI_PATH="$<TARGET_FILE:dep>")
add_dependencies(test_cli_explore dep)
dep_add_test(test_cli_bench SOURCES test_cli_bench.cc LIBS dep::core nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli_bench PRIVATE DEP_CLI_PATH="$<TARGET_FILE:dep>"
  DEP_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(test_cli_bench dep)
