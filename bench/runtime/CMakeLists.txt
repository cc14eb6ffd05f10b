adea_add_bench(bench_runtime LIBS adea_runtime SOURCES runtime_bench.cpp)
