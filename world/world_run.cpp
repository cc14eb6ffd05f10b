#include "world/world_run.hpp"

#include "adea/robot.pb.h"
#include "robot/genome_codec.hpp"
#include "world/assembly.hpp"

namespace adea::world {

namespace {

// Stands where the recorder stands in adea swarm, keeping nothing: the world's record batches
// (handed to `on_record`, if any), the IR transceivers' receptions (counted) and the SPI drivers'
// instantiation records. A FlushWorldRecord sent to it from outside asks the world for its last
// batch, on which it stops the run, as the recorder does at a swarm's end.
class RecordSink : public runtime::Actor {
public:
  RecordSink(std::function<void(const proto::WorldRecordBatch&)> on_record,
             std::uint64_t& receptions) {
    on<proto::WorldRecordStarted>(
        [this](proto::WorldRecordStarted&&, runtime::Context& ctx) { world_ = ctx.sender(); });
    on<proto::WorldRecordBatch>([on_record](proto::WorldRecordBatch&& m, runtime::Context& ctx) {
      if (on_record) {
        on_record(m);
      }
      if (m.final()) {
        ctx.runtime().request_stop();
      }
    });
    on<proto::ReceptionBatch>([&receptions](proto::ReceptionBatch&& m, runtime::Context&) {
      receptions += static_cast<std::uint64_t>(m.receptions_size());
    });
    on<proto::InstantiationRecord>([](proto::InstantiationRecord&&, runtime::Context&) {});
    on<proto::FlushWorldRecord>([this](proto::FlushWorldRecord&&, runtime::Context& ctx) {
      if (world_) {
        ctx.send(world_, proto::FlushWorldRecord{});
      } else {
        ctx.runtime()
            .request_stop(); // no record (world.poses_every 0 keeps none): nothing to wait for
      }
    });
  }

private:
  runtime::ActorRef world_;
};

} // namespace

FixedControllersRun run_fixed_controllers(const FixedControllersOptions& o) {
  const VirtualSwarmSetup setup = make_virtual_swarm_setup(o.config, o.robots, 0);
  FixedControllersRun result;

  runtime::RuntimeOptions ro;
  ro.threads = o.threads;
  runtime::Runtime rt(ro);
  const runtime::ActorRef sink = rt.spawn("record_sink", [on_record = o.on_record, &result] {
    return std::make_unique<RecordSink>(on_record, result.receptions);
  });
  const Ports ports = make_ports(o.robots, true);
  WorldActor* world_actor = nullptr;
  spawn_world(
      rt,
      WorldActorConfig{
          setup.world, o.robots, o.seed, ports, setup.config.world().poses_every(), sink, {}},
      world_actor);
  proto::Instantiate instantiate;
  *instantiate.mutable_genome() = robot::to_msg(o.genome);
  for (std::uint32_t i = 0; i < o.robots; ++i) {
    const robot::RobotDrivers d = robot::spawn_robot_drivers(
        rt, virtual_robot_config(rt, setup.robot, i, o.seed, 0, ports[i], sink));
    rt.send(d.spi_driver, instantiate);
    rt.send(d.ir_transceiver, instantiate);
  }
  // The world's ticks fall at k * tick_s; the last one, and the robots' exchanges at its instant,
  // run before the clock passes it.
  rt.run_until(runtime::Time{} +
               static_cast<std::int64_t>(o.ticks) * runtime::from_seconds(setup.world.tick_s));
  rt.send(sink, proto::FlushWorldRecord{});
  rt.run_until_quiescent(); // until the sink has the world's last batch (the world ticks on)
  result.virtual_s = runtime::to_seconds(rt.now());
  if (world_actor != nullptr) { // the run has stopped: nothing else touches the world now
    const sim::WorldPhysics& physics = world_actor->physics();
    result.robot_ticks = static_cast<std::uint64_t>(o.robots) * physics.tick();
    for (std::uint32_t i = 0; i < o.robots; ++i) {
      result.poses.push_back(physics.pose(i));
    }
  }
  rt.shutdown();
  return result;
}

} // namespace adea::world
