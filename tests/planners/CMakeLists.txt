# test_planners: the DEP planner's rules (roadmap, gains, selection, replanning) and the
# conformance suite every built-in planner passes.
dep_add_test(test_planners SOURCES test_dep_planner.cc test_planner_conformance.cc
  LIBS dep::planners dep::planning dep::map)
