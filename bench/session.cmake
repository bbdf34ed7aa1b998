# bench_session: the whole-stack flight (`dep fly`) on the built-in cafe.
add_executable(bench_session ${CMAKE_CURRENT_SOURCE_DIR}/bench_session.cc)
target_link_libraries(bench_session PRIVATE dep_session dep_io benchmark::benchmark)
dep_apply_flags(bench_session)
target_compile_definitions(bench_session PRIVATE DEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
