#include "robot/robot_group.hpp"

#include "robot/ga_actor.hpp"
#include "robot/ir_transceiver.hpp"
#include "robot/sim_pool.hpp"
#include "robot/spi_driver.hpp"

namespace adea::robot {

RobotSetup make_robot_setup(const proto::Config& effective, std::uint64_t generations) {
  RobotSetup s;
  s.model = std::make_shared<const sim::Model>(sim::make_model(effective.sim()));
  s.ga = sim::make_ga_params(effective.ga());
  sim::check_run_time(s.ga, *s.model, generations);
  s.timing = sim::robot_timing(effective.world());
  return s;
}

RobotGroupConfig robot_group_config(const RobotSetup& setup, std::uint32_t robot,
                                    std::uint64_t seed, std::uint32_t generations,
                                    std::shared_ptr<hal::SpiBus> bus,
                                    std::shared_ptr<hal::IrLink> link, runtime::ActorRef recorder) {
  RobotGroupConfig c;
  c.robot = robot;
  c.seed = seed;
  c.model = setup.model;
  c.ga = setup.ga;
  c.generations = generations;
  c.bus = std::move(bus);
  c.link = std::move(link);
  c.max_wheel_speed_steps_s = setup.timing.max_wheel_speed_steps_s;
  c.tick = runtime::from_seconds(setup.timing.tick_s);
  c.gene_period = runtime::from_seconds(setup.timing.ir_gene_period_s);
  c.recorder = recorder;
  return c;
}

namespace {

std::string actor_prefix(const RobotGroupConfig& c) {
  return "robot" + std::to_string(c.robot) + ".";
}

} // namespace

RobotDrivers spawn_robot_drivers(runtime::Runtime& rt, const RobotGroupConfig& c) {
  const std::string id = actor_prefix(c);
  RobotDrivers d;
  d.spi_driver = rt.spawn(id + "spi_driver", [c] {
    return std::make_unique<SpiDriver>(
        SpiDriverConfig{c.bus, c.model->activation_full_scale_raw, c.model->motor_bias,
                        c.max_wheel_speed_steps_s, c.tick, c.robot, c.model->fitness, c.recorder});
  });
  d.ir_transceiver = rt.spawn(id + "ir_transceiver", [c] {
    return std::make_unique<IrTransceiver>(
        IrTransceiverConfig{c.robot, c.link, c.gene_period, c.tick, c.recorder});
  });
  return d;
}

RobotGroup spawn_robot_group(runtime::Runtime& rt, const RobotGroupConfig& c) {
  const std::string id = actor_prefix(c);
  RobotGroup g;
  g.sim_pool = rt.spawn(id + "sim_pool", [c] {
    const double rate = c.pace_steps_per_s > 0.0 ? c.pace_steps_per_s : c.ga.sim_rate_steps_per_s;
    return std::make_unique<SimPool>(
        SimPoolConfig{c.model, static_cast<float>(rate), c.pace_by_cost, c.jobs_per_generation});
  });
  // Spawned in the group's order as before (sim pool, SPI driver, IR transceiver, GA): the order
  // of events at one instant follows it.
  const RobotDrivers d = spawn_robot_drivers(rt, c);
  g.spi_driver = d.spi_driver;
  g.ir_transceiver = d.ir_transceiver;
  g.ga = rt.spawn(id + "ga", [c, pool = g.sim_pool, spi = g.spi_driver, ir = g.ir_transceiver] {
    return std::make_unique<GaActor>(
        GaActorConfig{c.robot, c.seed, c.ga, c.generations, pool, c.recorder, spi, ir, c.resume});
  });
  return g;
}

} // namespace adea::robot
