# bench_sim: depth rendering on the paper's cafe world (160x120 and 640x480), clearance queries,
# ground-truth construction, the trajectory time model and a simulator tick.
add_executable(bench_sim ${CMAKE_CURRENT_SOURCE_DIR}/bench_sim.cc)
target_link_libraries(bench_sim PRIVATE dep_sim benchmark::benchmark_main)
target_include_directories(bench_sim PRIVATE ${PROJECT_SOURCE_DIR}/tests/sim)
target_compile_definitions(bench_sim PRIVATE DEP_DEFAULT_WORLDS_DIR="${DEP_DEFAULT_WORLDS_DIR}")
dep_apply_flags(bench_sim)
