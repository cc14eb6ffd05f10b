#pragma once
// One robot's actor group (GA, SimPool, SPI driver, IR transceiver) spawned into a runtime and
// wired to a SpiBus and an IrLink: the one assembly shared by the in-process swarm (virtual
// backends bound to the WorldActor) and `adea-robot` (spidev or TCP backends). Knows no world.
#include <memory>
#include <optional>
#include <string>

#include "adea/config.pb.h"
#include "hal/ir_link.hpp"
#include "hal/spi_bus.hpp"
#include "robot/ga_actor.hpp"
#include "runtime/runtime.hpp"
#include "sim/genetic_algorithm.hpp"
#include "sim/model.hpp"
#include "sim/world_physics.hpp"

namespace adea::robot {

// What a robot takes from its configuration, checked once and shared by every robot of a
// process: the embedded model, the GA's parameters, and its timing and top wheel speed
// (world.*, which a robot needs wherever its world is).
struct RobotSetup {
  std::shared_ptr<const sim::Model> model;
  sim::GaParams ga;
  sim::RobotTiming timing;
};

// From a configuration as a run uses it (sim::effective_config()), checked (sim::ConfigError
// naming the field), and that `generations` (0: until stopped) fit the runtime's clock.
RobotSetup make_robot_setup(const proto::Config& effective, std::uint64_t generations);

struct RobotGroupConfig {
  std::uint32_t robot = 0;
  std::uint64_t seed = 1;
  std::shared_ptr<const sim::Model> model;
  sim::GaParams ga;
  std::uint32_t generations = 0; // 0: until stopped
  // true: a generation's answer waits its simulated steps / ga.sim_rate_steps_per_s on the
  // runtime's clock (always under the virtual clock; under the real clock, to pace a desktop
  // like the board). false: as fast as the host computes.
  bool pace_by_cost = true;
  // The steps per second of the runtime's clock it is paced at; 0: ga.sim_rate_steps_per_s.
  // (adea-robot --sim-rate R on a clock K times the wall's: R / K, so R per wall second.)
  double pace_steps_per_s = 0.0;
  int jobs_per_generation = 1; // SimPoolConfig's
  std::shared_ptr<hal::SpiBus> bus;
  std::shared_ptr<hal::IrLink> link;
  int max_wheel_speed_steps_s = 0;
  runtime::Duration tick{};        // the SPI cycle
  runtime::Duration gene_period{}; // one gene on IR every...
  // generations, receptions, injections, instantiations, EvolutionFinished
  runtime::ActorRef recorder;
  std::optional<GaResume> resume{}; // adea-robot on its own database: where its GA goes on from
};

// The one place a RobotGroupConfig is made (adea swarm's robots, adea-robot's): its model, GA,
// top wheel speed, SPI cycle and gene period from `setup`, the rest as given; pace_by_cost,
// jobs_per_generation and resume at their defaults for the caller to set.
RobotGroupConfig robot_group_config(const RobotSetup& setup, std::uint32_t robot,
                                    std::uint64_t seed, std::uint32_t generations,
                                    std::shared_ptr<hal::SpiBus> bus,
                                    std::shared_ptr<hal::IrLink> link, runtime::ActorRef recorder);

struct RobotGroup {
  runtime::ActorRef ga, sim_pool, spi_driver, ir_transceiver;
};

// Spawns the four actors named "robot<K>.<role>"; send the GA a proto::StartEvolution to begin.
RobotGroup spawn_robot_group(runtime::Runtime& rt, const RobotGroupConfig& config);

// The robot's side of reality alone: its SPI driver and IR transceiver, named as in its group
// (the one place they are built; spawn_robot_group calls it). No GA drives them: send both the
// same proto::Instantiate to run a controller. config's ga, generations, pacing and resume are
// not used.
struct RobotDrivers {
  runtime::ActorRef spi_driver, ir_transceiver;
};
RobotDrivers spawn_robot_drivers(runtime::Runtime& rt, const RobotGroupConfig& config);

} // namespace adea::robot
