# actors/: where the robot's algorithm (sim/) meets the runtime (runtime/) and the hardware (hal/).
adea_add_library(adea_actors
  evolution.cpp
  ga_actor.cpp
  results_db.cpp
  sim_pool.cpp)
target_link_libraries(adea_actors PUBLIC adea_runtime adea_sim adea_proto SQLite::SQLite3)
