# Scenario files (YAML), built-in scenarios, images (PNG), JSON results.
set(DEP_BUILTIN_SCENARIO_DIR ${PROJECT_SOURCE_DIR}/scenarios)
dep_add_component(io SOURCES scenario_loader.cc builtin_scenarios.cc image.cc)
target_link_libraries(dep_io PUBLIC dep_core dep_geometry dep_sim PRIVATE yaml-cpp nlohmann_json::nlohmann_json PNG::PNG)
