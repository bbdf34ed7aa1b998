# Scenario files (YAML), built-in scenarios, images (PNG), JSON results.
set(DEP_BUILTIN_SCENARIO_DIR ${PROJECT_SOURCE_DIR}/scenarios)
# The built-in scenarios are compiled in, so `loadScenario("cafe")` works from any folder. The
# generated file is rebuilt when a scenario file changes; a new file re-runs the configure step.
file(GLOB DEP_BUILTIN_SCENARIO_FILES CONFIGURE_DEPENDS ${DEP_BUILTIN_SCENARIO_DIR}/*.yaml)
set(DEP_EMBEDDED_SCENARIOS_CC ${CMAKE_CURRENT_BINARY_DIR}/embedded_scenarios.cc)
add_custom_command(OUTPUT ${DEP_EMBEDDED_SCENARIOS_CC}
  COMMAND ${CMAKE_COMMAND} -DDIR=${DEP_BUILTIN_SCENARIO_DIR} -DOUTPUT=${DEP_EMBEDDED_SCENARIOS_CC}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_scenarios.cmake
  DEPENDS ${DEP_BUILTIN_SCENARIO_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_scenarios.cmake
  COMMENT "Embedding the built-in scenarios"
  VERBATIM)
dep_add_component(io SOURCES scenario_loader.cc builtin_scenarios.cc image.cc params_file.cc
  ${DEP_EMBEDDED_SCENARIOS_CC})
target_include_directories(dep_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dep_io PUBLIC dep_core dep_geometry dep_sim dep_planning PRIVATE yaml-cpp nlohmann_json::nlohmann_json PNG::PNG)
