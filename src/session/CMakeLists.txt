# The closed loop: simulator + map + planner, metrics and output files.
dep_add_component(session SOURCES coverage.cc fly_session.cc outputs.cc world_render.cc compute_charge.cc
  explore_session.cc roadmap_render.cc)
target_link_libraries(dep_session PUBLIC dep_core dep_geometry dep_map dep_sim dep_io dep_planning PRIVATE nlohmann_json::nlohmann_json)
