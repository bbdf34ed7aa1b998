# bench_session
