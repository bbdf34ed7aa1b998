# bench_planning: nearest neighbours (kd-tree vs linear), Dijkstra / A* on roadmaps, collision
# checks, and the node gain at 2.5 and 3.0 m on synthetic office-scale maps.
add_executable(bench_planning ${CMAKE_CURRENT_SOURCE_DIR}/bench_planning.cc)
target_link_libraries(bench_planning PRIVATE dep_planning benchmark::benchmark_main)
target_include_directories(bench_planning PRIVATE ${PROJECT_SOURCE_DIR}/tests/planning)
dep_apply_flags(bench_planning)
