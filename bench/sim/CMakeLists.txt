adea_add_bench(bench_sim LIBS adea_sim SOURCES bench_sim.cpp)
