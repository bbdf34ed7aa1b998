add_executable(dep main.cc bench_command.cc)
target_link_libraries(dep PRIVATE dep_bench dep_session dep_planners dep_io dep_sim dep_map CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(dep PRIVATE DEP_VERSION="${PROJECT_VERSION}" DEP_DEFAULT_WORLDS_DIR="${DEP_DEFAULT_WORLDS_DIR}"
  DEP_SOURCE_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")
dep_apply_flags(dep)
install(TARGETS dep RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/tools/bench_plots.py DESTINATION ${CMAKE_INSTALL_DATADIR}/dep/tools)
