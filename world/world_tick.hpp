#pragma once
// The steps of a world tick that the in-process world actor and the TCP world server share: the
// bodies (sim::WorldPhysics) and the IR medium (sim::IrMedium) on one side, the robots' ports
// (hal::VirtualPort) on the other.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "adea/hal.pb.h"
#include "hal/virtual_port.hpp"
#include "sim/ir_medium.hpp"
#include "sim/world_physics.hpp"

namespace adea::world {

using Ports = std::vector<std::shared_ptr<hal::VirtualPort>>;

// An onlooker of the world, called after each tick with the world's time, its bodies and the
// gene packets the IR medium delivered in that tick (adea's live view). It sees and changes
// nothing of the run; it may take its time (pacing a virtual run to a person's eye), which
// under the virtual clock changes no result.
using TickObserver = std::function<void(double t_s, const sim::WorldPhysics& world,
                                        const std::vector<sim::IrDelivery>& delivered)>;

// The wheel speeds each robot last sent through its port, into `commands` (one per port).
void read_commands(const Ports& ports, std::vector<sim::WheelSpeeds>& commands);

// Robot `robot`'s sensor frame at the world's current tick, as a plain frame (the in-process
// path) and as its message (the wire's).
hal::Frame sensed_frame(const sim::WorldPhysics& world, std::uint32_t robot);
proto::SensorFrame sense_frame(const sim::WorldPhysics& world, std::uint32_t robot);

// Carries gene packets between the ports and the medium, with buffers reused across ticks.
class IrCarrier {
public:
  // Puts on the air what every robot has transmitted through its port since the last call.
  void collect(const Ports& ports, sim::IrMedium& medium);
  // Hands every packet heard by `now_s` to its receiver's port.
  void deliver(double now_s, const sim::WorldPhysics& world, sim::IrMedium& medium,
               const Ports& ports);
  // What the robots' world-driven transceivers (hal::VirtualPort) do at a tick: before
  // collect(), their packets begun by `now`; after deliver(), what they kept of the packets
  // heard, into `kept` (cleared first), in robot order.
  void run_transmissions(std::chrono::nanoseconds now, const Ports& ports);
  void run_receptions(std::chrono::nanoseconds now, const Ports& ports,
                      proto::ReceptionBatch& kept);
  // What the last deliver() handed on.
  const std::vector<sim::IrDelivery>& delivered() const { return heard_; }

private:
  std::vector<hal::TimedPacket> sent_;
  std::vector<sim::IrDelivery> heard_;
};

} // namespace adea::world
