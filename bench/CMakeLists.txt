# Google Benchmark micro-benchmarks, one executable per component.
