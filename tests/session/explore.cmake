# test_explore_session: the closed loop (runExploration) with scripted planners on small analytic
# rooms: statuses, compute charging, determinism, coverage, replanning, parameters and metrics.
dep_add_test(test_explore_session SOURCES test_explore_session.cc
  LIBS dep::session dep::io dep::planning nlohmann_json::nlohmann_json)
