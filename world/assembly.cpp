#include "world/assembly.hpp"

#include "hal/virtual_port.hpp"
#include "sim/config_error.hpp"
#include "sim/effective_config.hpp"
#include "world/world_record.hpp"

namespace adea::world {

VirtualSwarmSetup make_virtual_swarm_setup(const proto::Config& given, std::uint32_t robots,
                                           std::uint64_t generations) {
  if (robots < 1) {
    throw sim::ConfigError("--robots", "must be at least 1");
  }
  VirtualSwarmSetup s;
  s.config = sim::effective_config(given);
  s.robot = robot::make_robot_setup(s.config, generations);
  s.world = sim::make_world_params(s.config.world(), s.robot.model->sensor_table);
  sim::check_bodies_fit(s.world, robots);
  check_poses_every(s.config.world());
  return s;
}

Ports make_ports(std::uint32_t robots, bool world_drives) {
  Ports ports;
  for (std::uint32_t i = 0; i < robots; ++i) {
    ports.push_back(std::make_shared<hal::VirtualPort>(world_drives));
  }
  return ports;
}

runtime::ActorRef spawn_world(runtime::Runtime& rt, WorldActorConfig config, WorldActor*& actor) {
  return rt.spawn("world", [config, &actor] {
    auto w = std::make_unique<WorldActor>(config);
    actor = w.get();
    return w;
  });
}

robot::RobotGroupConfig virtual_robot_config(runtime::Runtime& rt, const robot::RobotSetup& setup,
                                             std::uint32_t robot, std::uint64_t seed,
                                             std::uint32_t generations,
                                             const std::shared_ptr<hal::VirtualPort>& port,
                                             const runtime::ActorRef& recorder) {
  return robot::robot_group_config(
      setup, robot, seed, generations, std::make_shared<hal::VirtualSpiBus>(port),
      std::make_shared<hal::VirtualIrLink>(port, [&rt] { return runtime::to_seconds(rt.now()); }),
      recorder);
}

} // namespace adea::world
