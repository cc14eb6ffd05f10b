#pragma once
// The virtual world (virtual runs only): owns the N bodies in the arena and, every tick, drives
// them with the wheel speeds their robots last sent, publishes each robot's sensor frame, and
// carries infra-red gene packets between robots (the IR medium). The robots reach it only
// through their hal::VirtualPort, so they cannot tell it from a real e-puck.
//
// IR medium: a packet takes the gene's air time from the instant it was sent; it is delivered at
// the first tick at or after its end to every robot whose centre is then within ir_range_mm of
// the sender's, unless that robot is itself transmitting at that instant (a robot that is
// sending does not hear: libIrcom) or the packet is lost (ir_loss_probability, drawn per
// receiver from the stream (seed, receiver, ir_loss, packet number)).
#include <deque>
#include <memory>
#include <vector>

#include "hal/virtual_port.hpp"
#include "runtime/actor.hpp"
#include "sim/world_physics.hpp"

namespace adea::actors {

struct WorldActorConfig {
  sim::WorldParams params;
  std::uint32_t robots = 0;
  std::uint64_t seed = 1;
  std::vector<std::shared_ptr<hal::VirtualPort>> ports; // one per robot
};

// The IR medium on its own, so that its rules are testable without a runtime.
class IrMedium {
public:
  IrMedium(const sim::WorldParams& params, std::uint64_t seed, std::uint32_t robots);
  void transmitted(std::uint32_t sender, const hal::TimedPacket& packet);
  // Puts on the air what every robot has transmitted through its port since the last call.
  void collect(const std::vector<std::shared_ptr<hal::VirtualPort>>& ports);
  // Delivers every packet whose air time has ended by `now_s`, by the bodies' current positions.
  void deliver(double now_s, const sim::WorldPhysics& world,
               const std::vector<std::shared_ptr<hal::VirtualPort>>& ports);
  std::uint64_t delivered() const { return delivered_; }
  std::uint64_t lost() const { return lost_; }
  std::uint64_t deaf() const { return deaf_; }

private:
  struct InFlight {
    double start_s, end_s;
    std::uint32_t sender;
    std::uint64_t number; // in order of transmission: the tie-break that keeps delivery ordered
    proto::GenePacket packet;
  };
  bool transmitting(std::uint32_t robot, double at_s) const;

  float range_mm_;
  double air_time_s_;
  float loss_;
  std::uint64_t seed_;
  std::deque<InFlight> in_flight_; // ordered by (end, number)
  struct AirTime {
    double start_s, end_s;
  };
  std::vector<std::deque<AirTime>> recent_; // per robot: its packets still on air or just off
  std::uint64_t next_number_ = 0;
  std::uint64_t delivered_ = 0, lost_ = 0, deaf_ = 0;
  std::vector<std::uint32_t> neighbours_;
  std::vector<hal::TimedPacket> sent_; // collect()'s scratch
};

// What the world's tick does in the in-process world actor and in the TCP world server alike.
// The wheel speeds each robot last sent through its port, into `commands` (one per port).
void read_commands(const std::vector<std::shared_ptr<hal::VirtualPort>>& ports,
                   std::vector<sim::WheelSpeeds>& commands);
// Robot `robot`'s sensor frame at the world's current tick.
proto::SensorFrame sense_frame(const sim::WorldPhysics& world, std::uint32_t robot);

class WorldActor : public runtime::Actor {
public:
  explicit WorldActor(WorldActorConfig config);
  void started(runtime::Context& ctx) override;
  const sim::WorldPhysics& physics() const { return physics_; }
  const IrMedium& medium() const { return medium_; }

private:
  void tick(runtime::Context& ctx);

  WorldActorConfig config_;
  sim::WorldPhysics physics_;
  IrMedium medium_;
  std::vector<sim::WheelSpeeds> commands_;
};

} // namespace adea::actors
