adea_add_bench(bench_evolve LIBS adea_actors SOURCES bench_evolve.cpp)
adea_add_bench(bench_results_db LIBS adea_robot_actors SOURCES bench_results_db.cpp)
