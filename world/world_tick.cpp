#include "world/world_tick.hpp"

#include <algorithm>

namespace adea::world {

void read_commands(const Ports& ports, std::vector<sim::WheelSpeeds>& commands) {
  for (std::size_t i = 0; i < ports.size(); ++i) {
    const auto c = ports[i]->speeds();
    commands[i] = {c.left_steps_s, c.right_steps_s};
  }
}

hal::Frame sensed_frame(const sim::WorldPhysics& world, std::uint32_t robot) {
  const auto raw = world.sense(robot);
  static_assert(raw.size() == hal::Frame::kMaxReadings);
  hal::Frame frame;
  std::copy(raw.begin(), raw.end(), frame.proximity.begin());
  frame.readings = static_cast<std::uint32_t>(raw.size());
  frame.sequence = world.tick();
  return frame;
}

proto::SensorFrame sense_frame(const sim::WorldPhysics& world, std::uint32_t robot) {
  return hal::to_proto(sensed_frame(world, robot));
}

void IrCarrier::collect(const Ports& ports, sim::IrMedium& medium) {
  for (std::uint32_t i = 0; i < ports.size(); ++i) {
    sent_.clear();
    ports[i]->take_transmitted(sent_);
    for (const auto& p : sent_) {
      medium.transmitted(i, p.sent_at_s, p.packet);
    }
  }
}

void IrCarrier::run_transmissions(std::chrono::nanoseconds now, const Ports& ports) {
  for (const auto& port : ports) {
    port->run_transmissions(now);
  }
}

void IrCarrier::run_receptions(std::chrono::nanoseconds now, const Ports& ports,
                               proto::ReceptionBatch& kept) {
  kept.Clear();
  for (const auto& port : ports) {
    port->run_receptions(now, kept);
  }
}

void IrCarrier::deliver(double now_s, const sim::WorldPhysics& world, sim::IrMedium& medium,
                        const Ports& ports) {
  heard_.clear();
  medium.deliver(now_s, world, heard_);
  for (const auto& d : heard_) {
    ports[d.receiver]->deliver(d.packet);
  }
}

} // namespace adea::world
