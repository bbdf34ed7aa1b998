# test_obstacle_tracker: the dynamic obstacle tracker on simulated rooms with walkers (the
# simulator's truth is the oracle), false positives on static scenes, track identity, the threat
# check on scripted obstacles (analytic answers), parameter validation.
dep_add_test(test_obstacle_tracker
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_obstacle_tracker.cc
  LIBS dep::planning dep::sim dep::map)
