# bench_map: depth-frame integration (DEP vs OctoMap), ESDF updates, dense vs hashed voxel storage.
add_executable(bench_map ${CMAKE_CURRENT_SOURCE_DIR}/bench_map.cc)
target_link_libraries(bench_map PRIVATE dep_map ${OCTOMAP_LIBRARIES} benchmark::benchmark_main)
target_include_directories(bench_map PRIVATE ${PROJECT_SOURCE_DIR}/tests/map)
target_include_directories(bench_map SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
dep_apply_flags(bench_map)
