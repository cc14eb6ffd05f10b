#pragma once
// The parts of an in-process virtual swarm: its configuration checked once, one port per body,
// the world actor, and each robot's actor-group configuration bound to its port through hal's
// virtual backends. adea swarm (swarm.hpp) and the fixed-controller run (world_run.hpp) are both
// made of them, so that the reality side is the same in both.
#include <cstdint>

#include "adea/config.pb.h"
#include "robot/robot_group.hpp"
#include "runtime/runtime.hpp"
#include "sim/world_physics.hpp"
#include "world/world_actor.hpp"
#include "world/world_tick.hpp"

namespace adea::world {

// What a virtual swarm takes from its configuration, checked before anything is built.
struct VirtualSwarmSetup {
  proto::Config config; // effective (sim::effective_config())
  robot::RobotSetup robot;
  sim::WorldParams world;
};

// Throws sim::ConfigError naming the field: fewer than one robot (as --robots), a configuration
// out of range, `robots` bodies that do not fit the arena, a bad world.poses_every.
VirtualSwarmSetup make_virtual_swarm_setup(const proto::Config& given, std::uint32_t robots,
                                           std::uint64_t generations);

// One fresh port per robot; `world_drives` (the virtual clock): the world runs each robot's SPI
// exchange and IR poll inside its tick (hal::VirtualPort).
Ports make_ports(std::uint32_t robots, bool world_drives);

// The world actor, which `actor` points to once the runtime has made it.
runtime::ActorRef spawn_world(runtime::Runtime& rt, WorldActorConfig config, WorldActor*& actor);

// Robot `robot`'s group configuration (robot::robot_group_config()), its SPI bus and IR link
// bound to `port`, the link's clock the runtime's.
robot::RobotGroupConfig virtual_robot_config(runtime::Runtime& rt, const robot::RobotSetup& setup,
                                             std::uint32_t robot, std::uint64_t seed,
                                             std::uint32_t generations,
                                             const std::shared_ptr<hal::VirtualPort>& port,
                                             const runtime::ActorRef& recorder);

} // namespace adea::world
