# world/: reality for virtual robots. The world's tick over the bodies and the IR medium (both pure,
# in sim/), as an actor in the in-process swarm and as the TCP server of `adea world`, the world
# record (an observer of the tick), the swarm's assembly (N robot groups, one world, one recorder,
# in one runtime; its parts in assembly), and the reality side alone under fixed controllers
# (world_run: no GA, for adea bench's world128).
adea_add_library(adea_world
  assembly.cpp
  swarm.cpp
  world_actor.cpp
  world_record.cpp
  world_server.cpp
  world_run.cpp
  world_tick.cpp)
target_link_libraries(adea_world PUBLIC adea_robot adea_results Boost::headers Threads::Threads)
