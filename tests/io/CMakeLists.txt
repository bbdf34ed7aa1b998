# test_io: scenario files and built-in scenarios.
dep_add_test(test_io
  SOURCES test_scenario_loader.cc test_builtin_scenarios.cc
  LIBS dep::io dep::sim dep::core)
