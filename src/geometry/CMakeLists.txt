dep_add_component(geometry SOURCES camera_model.cc trajectory_time.cc)
target_link_libraries(dep_geometry PUBLIC dep_core)
