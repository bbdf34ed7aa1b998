# test_params_file: params files (YAML -> ParamSet with file:line sources), --set overrides and
# the params JSON of metrics.json.
dep_add_test(test_params_file SOURCES test_params_file.cc LIBS dep::io dep::planning
  nlohmann_json::nlohmann_json)
