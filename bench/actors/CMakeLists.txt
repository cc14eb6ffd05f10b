adea_add_bench(bench_evolve LIBS adea_actors SOURCES bench_evolve.cpp)
