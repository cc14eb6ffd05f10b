# actors/: where the robot's algorithm (sim/) meets the runtime (runtime/) and the hardware (hal/).
# adea_robot_actors: one robot's side only (what adea-robot links): no world code in it.
adea_add_library(adea_robot_actors
  db_writer.cpp
  evolution.cpp
  ga_actor.cpp
  ir_transceiver.cpp
  recorder.cpp
  results_db.cpp
  results_db_runs.cpp
  robot_group.cpp
  sim_pool.cpp
  spi_driver.cpp)
target_link_libraries(adea_robot_actors PUBLIC adea_runtime adea_sim adea_hal adea_proto
                                               SQLite::SQLite3 Threads::Threads)
# adea_actors: the robot side plus the world (WorldActor, the in-process swarm, the TCP world
# server) and the research workloads: what the adea command and the tests link.
adea_add_library(adea_actors
  swarm.cpp
  workloads.cpp
  world_actor.cpp
  world_server.cpp)
target_link_libraries(adea_actors PUBLIC adea_robot_actors Boost::headers Threads::Threads)
