adea_add_test(test_actors LABEL actors LIBS adea_actors SOURCES evolution_test.cpp evolution_works_test.cpp results_db_test.cpp
  ir_medium_test.cpp robot_actors_test.cpp sim_pool_test.cpp swarm_test.cpp)
