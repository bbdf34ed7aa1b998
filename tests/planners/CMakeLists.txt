# test_planners: the DEP planner's rules (roadmap, gains, selection, replanning) and the
# conformance suite every built-in planner passes.
dep_add_test(test_planners SOURCES test_dep_planner.cc test_planner_conformance.cc
  test_frontier_planner.cc test_rhnbv_planner.cc test_aep_planner.cc test_oracle_planner.cc
  test_motion_checks.cc
  LIBS dep::planners dep::planning dep::map)
# test_dep_explore_slow: closed-loop explorations of built-in scenarios against the issue-3
# targets (coverage, completion, no static collisions). Label `slow`: minutes, not seconds.
dep_add_test(test_dep_explore_slow SOURCES test_dep_explore_slow.cc
  LIBS dep::session dep::planners dep::io LABELS slow)
