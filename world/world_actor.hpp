#pragma once
// The virtual world (virtual runs only): owns the N bodies in the arena and, every tick, drives
// them with the wheel speeds their robots last sent, publishes each robot's sensor frame, and
// carries infra-red gene packets between robots (the IR medium). The robots reach it only
// through their hal::VirtualPort, so they cannot tell it from a real e-puck.
//
// The IR medium's rules are sim::IrMedium's (sim/ir_medium.hpp).
//
// Its world record (world_record.hpp) observes every tick; each robot's frames carry the record's
// truth about its body. With a recorder, the world announces its record (WorldRecordStarted),
// sends it a WorldRecordBatch whenever one is ready, and its last one when the recorder asks
// (FlushWorldRecord).
//
// Robots on world-driven ports (hal/virtual_port.hpp) are driven inside the world's tick: their
// SPI exchanges, their transceivers' transmissions and receptions; the receptions those keep go
// to the recorder as one proto::ReceptionBatch per tick.
#include <memory>
#include <vector>

#include "runtime/actor.hpp"
#include "sim/ir_medium.hpp"
#include "sim/world_physics.hpp"
#include "world/world_record.hpp"
#include "world/world_tick.hpp"

namespace adea::world {

struct WorldActorConfig {
  sim::WorldParams params;
  std::uint32_t robots = 0;
  std::uint64_t seed = 1;
  Ports ports; // one per robot
  std::uint32_t poses_every = WorldRecordOptions{}.poses_every;
  // The world record's batches and the world-driven robots' receptions; empty: none are sent.
  runtime::ActorRef recorder;
  TickObserver on_tick; // empty: none
};

class WorldActor : public runtime::Actor {
public:
  explicit WorldActor(WorldActorConfig config);
  void started(runtime::Context& ctx) override;
  const sim::WorldPhysics& physics() const { return physics_; }
  const sim::IrMedium& medium() const { return medium_; }

private:
  void tick(runtime::Context& ctx);

  WorldActorConfig config_;
  sim::WorldPhysics physics_;
  WorldRecord record_;
  sim::IrMedium medium_;
  IrCarrier carrier_;
  std::vector<sim::WheelSpeeds> commands_;
  proto::ReceptionBatch kept_; // a tick's receptions by world-driven robots
};

} // namespace adea::world
