# bench_sim
