adea_add_test(test_actors LABEL actors LIBS adea_actors SOURCES evolution_test.cpp results_db_test.cpp)
