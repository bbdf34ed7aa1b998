# The exploration planners (DEP; the baselines come in their own folders) and their registration.
dep_add_component(planners SOURCES
  dep/dep_params.cc
  dep/dep_planner.cc
  frontier/frontier_planner.cc
  rhnbv/rhnbv_planner.cc
  aep/aep_planner.cc
  oracle/oracle_planner.cc
  motion_checks.cc
  builtin_planners.cc)
target_link_libraries(dep_planners PUBLIC dep_planning dep_map dep_core dep_geometry)
# The Oracle reads the ground truth's types (TruthGrid, ObservableSet): the declared exception.
target_link_libraries(dep_planners PRIVATE dep_sim)
