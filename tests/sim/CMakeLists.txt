adea_add_test(test_sim LABEL sim LIBS adea_sim SOURCES
  batch_evaluation_test.cpp
  controller_test.cpp
  evaluation_test.cpp
  fitness_test.cpp
  genetic_algorithm_test.cpp
  kinematics_test.cpp
  model_test.cpp
  rng_test.cpp
  sensor_geometry_test.cpp
  sensor_table_test.cpp
  world_physics_test.cpp)
