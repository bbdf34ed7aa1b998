# bench_tracker: DynamicObstacleTracker::update per frame (160x120 and 640x480) with walkers in
# view, and the trajectory threat check.
add_executable(bench_tracker ${CMAKE_CURRENT_SOURCE_DIR}/bench_tracker.cc)
target_link_libraries(bench_tracker PRIVATE dep_planning dep_sim dep_map benchmark::benchmark_main)
dep_apply_flags(bench_tracker)
