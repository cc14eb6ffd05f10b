#include "hal/virtual_port.hpp"

#include "hal/drain.hpp"

namespace adea::hal {

proto::SensorFrame VirtualPort::exchange(const proto::MotorCommand& command) {
  std::lock_guard lock(mutex_);
  command_ = command;
  return frame_;
}

void VirtualPort::transmit(double now_s, const proto::GenePacket& packet) {
  std::lock_guard lock(mutex_);
  outbox_.push_back({now_s, packet});
}

void VirtualPort::take_received(std::vector<proto::GenePacket>& out) {
  std::lock_guard lock(mutex_);
  drain(inbox_, out);
}

proto::MotorCommand VirtualPort::command() const {
  std::lock_guard lock(mutex_);
  return command_;
}

void VirtualPort::publish_frame(proto::SensorFrame frame) {
  std::lock_guard lock(mutex_);
  frame_ = std::move(frame);
}

void VirtualPort::take_transmitted(std::vector<TimedPacket>& out) {
  std::lock_guard lock(mutex_);
  drain(outbox_, out);
}

void VirtualPort::deliver(const proto::GenePacket& packet) {
  std::lock_guard lock(mutex_);
  inbox_.push_back(packet);
}

} // namespace adea::hal
