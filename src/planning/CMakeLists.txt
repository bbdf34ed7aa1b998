# Planning building blocks: nearest neighbours, roadmap, graph search, collision checking, gain,
# and the planner interface and registry. nanoflann is an implementation detail (header-only, never
# in a public header).
find_package(nanoflann REQUIRED)
find_package(NLopt REQUIRED)
dep_add_component(planning SOURCES
  exploration_planner.cc
  param_set.cc
  planner_registry.cc
  nearest_neighbors.cc
  roadmap.cc
  graph_search.cc
  collision_checker.cc
  profile_check.cc
  gain_evaluator.cc
  free_space_search.cc
  obstacle_predictor.cc
  obstacle_tracker.cc
  trajectory_optimizer.cc)
target_link_libraries(dep_planning PUBLIC dep_map dep_core dep_geometry PRIVATE nanoflann::nanoflann NLopt::nlopt)
