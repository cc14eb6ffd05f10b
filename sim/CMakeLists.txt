# sim/: pure computation. No actors, no I/O, no clocks: a function of its inputs and its seed.
adea_add_library(adea_sim
  controller.cpp
  evaluation.cpp
  kinematics.cpp
  model.cpp
  sensor_geometry.cpp
  sensor_table.cpp)
target_link_libraries(adea_sim PUBLIC adea_proto)
