dep_add_component(core SOURCES types.cc rng.cc config_error.cc clock.cc log.cc paths.cc robot_params.cc)
target_link_libraries(dep_core PUBLIC Eigen3::Eigen)
