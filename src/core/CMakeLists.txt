dep_add_component(core SOURCES types.cc rng.cc config_error.cc clock.cc log.cc paths.cc robot_params.cc files.cc)
target_link_libraries(dep_core PUBLIC Eigen3::Eigen)
target_include_directories(dep_core PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)
