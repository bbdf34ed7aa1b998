# bench_planners: one DEP iteration (sampling, gains, search, refinement) and one replan around
# a walker, on an office-scale synthetic hall.
add_executable(bench_planners ${CMAKE_CURRENT_SOURCE_DIR}/bench_planners.cc)
target_link_libraries(bench_planners PRIVATE dep_planners benchmark::benchmark_main)
target_include_directories(bench_planners PRIVATE ${PROJECT_SOURCE_DIR}/tests/planning)
dep_apply_flags(bench_planners)
