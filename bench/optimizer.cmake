# bench_optimizer: DEP's ESDF-based refinement, every algorithm at several evaluation budgets, on
# DEP-like paths through random halls: objective reached, ratios, evaluations and time per call.
add_executable(bench_optimizer ${CMAKE_CURRENT_SOURCE_DIR}/bench_optimizer.cc)
target_link_libraries(bench_optimizer PRIVATE dep_planning benchmark::benchmark_main)
target_include_directories(bench_optimizer PRIVATE ${PROJECT_SOURCE_DIR}/tests/planning)
dep_apply_flags(bench_optimizer)
