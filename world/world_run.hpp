#pragma once
// The reality side of a virtual swarm alone: the world actor, every robot's SPI driver and IR
// transceiver bound to it through hal's virtual ports, and the world record, with every robot
// running one fixed controller from t = 0 and no GA, no simulation pool. What `adea bench`'s
// world128 measures: the cost of the world and the robots' drivers per robot-tick.
#include <cstdint>
#include <functional>
#include <vector>

#include "adea/config.pb.h"
#include "adea/records.pb.h"
#include "sim/controller.hpp"
#include "sim/kinematics.hpp"
#include "sim/workloads.hpp"

namespace adea::world {

struct FixedControllersOptions {
  proto::Config config; // as given (sim::effective_config() is applied); world.* shapes the world
  std::uint32_t robots = 128;
  std::uint64_t ticks = 2500; // world ticks to run (2500: 100 virtual s at world.tick_s 0.04)
  std::uint64_t seed = 1;     // the world's (start poses, noise, IR losses)
  unsigned threads = 0;       // the runtime's (0: all hardware threads)
  sim::Genome genome = sim::kAvoiderGenome; // every robot's controller
  // Every batch of the world record (world.poses_every), the last one included; empty: they are
  // dropped, as a recorder that keeps nothing would.
  std::function<void(const proto::WorldRecordBatch&)> on_record;
};

struct FixedControllersRun {
  std::uint64_t robot_ticks = 0; // robots x world ticks run
  double virtual_s = 0.0;        // the run's end on the virtual clock
  std::uint64_t receptions = 0;  // genes the robots' IR transceivers kept
  std::vector<sim::Pose> poses;  // every body's at the end
};

// Throws sim::ConfigError for a bad configuration (or bodies that do not fit the arena).
FixedControllersRun run_fixed_controllers(const FixedControllersOptions& options);

} // namespace adea::world
