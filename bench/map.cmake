# bench_map
