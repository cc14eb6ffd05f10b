# sim/: pure computation. No actors, no I/O, no clocks: a function of its inputs and its seed.
adea_add_library(adea_sim
  controller.cpp
  evaluation.cpp
  kinematics.cpp
  model.cpp
  sensor_geometry.cpp
  genetic_algorithm.cpp
  sensor_table.cpp
  world_physics.cpp)
target_link_libraries(adea_sim PUBLIC adea_proto)
