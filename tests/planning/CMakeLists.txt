# test_planning: nearest neighbours (kd-tree vs linear oracle), roadmap and graph search (vs
# Floyd-Warshall), collision checking (vs analytic sweep and dense sampling), gain (vs brute
# force), ParamSet and PlannerRegistry, flown-profile checks (vs a dense sweep).
dep_add_test(test_planning
  SOURCES
    test_nearest_neighbors.cc
    test_roadmap_search.cc
    test_collision_checker.cc
    test_gain_evaluator.cc
    test_param_set_registry.cc
    test_free_space_search.cc
    test_profile_check.cc
  LIBS dep::planning)
# Each part keeps its own test target in its own file.
foreach(part tracker optimizer)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake OPTIONAL)
endforeach()
