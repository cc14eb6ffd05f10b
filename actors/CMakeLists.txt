# actors/: where the robot's algorithm (sim/) meets the runtime (runtime/) and the hardware (hal/).
adea_add_library(adea_actors
  evolution.cpp
  ga_actor.cpp
  ir_transceiver.cpp
  recorder.cpp
  results_db.cpp
  sim_pool.cpp
  spi_driver.cpp
  swarm.cpp
  world_actor.cpp)
target_link_libraries(adea_actors PUBLIC adea_runtime adea_sim adea_hal adea_proto SQLite::SQLite3)
