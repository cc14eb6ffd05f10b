#include "hal/virtual_port.hpp"

#include "hal/drain.hpp"

namespace adea::hal {

proto::SensorFrame VirtualPort::exchange(const proto::MotorCommand& command) {
  const auto lock = guard();
  command_ = speeds_of(command);
  return frame_;
}

void VirtualPort::transmit(double now_s, const proto::GenePacket& packet) {
  const auto lock = guard();
  outbox_.push_back({now_s, packet});
}

void VirtualPort::take_received(std::vector<proto::GenePacket>& out) {
  const auto lock = guard();
  drain(inbox_, out);
}

bool VirtualPort::attach_exchange(WorldExchange exchange) {
  if (!world_drives_) {
    return false;
  }
  exchange_ = std::move(exchange);
  return true;
}

bool VirtualPort::attach_ir_poll(WorldIrPoll poll) {
  if (!world_drives_) {
    return false;
  }
  ir_poll_ = std::move(poll);
  return true;
}

proto::MotorCommand VirtualPort::command() const {
  return to_proto(speeds());
}

MotorSpeeds VirtualPort::speeds() const {
  const auto lock = guard();
  return command_;
}

void VirtualPort::publish_frame(proto::SensorFrame frame) {
  const auto lock = guard();
  frame_ = std::move(frame);
}

void VirtualPort::publish(const Frame& frame) {
  if (exchange_) {
    command_ = exchange_(frame); // a world-driven port: no lock, no copy
    return;
  }
  publish_frame(to_proto(frame));
}

void VirtualPort::run_transmissions(std::chrono::nanoseconds now) {
  if (ir_poll_.transmitted) {
    ir_poll_.transmitted(now, outbox_);
  }
}

void VirtualPort::take_transmitted(std::vector<TimedPacket>& out) {
  const auto lock = guard();
  drain(outbox_, out);
}

void VirtualPort::deliver(const proto::GenePacket& packet) {
  const auto lock = guard();
  inbox_.push_back(packet);
}

void VirtualPort::run_receptions(std::chrono::nanoseconds now, proto::ReceptionBatch& kept) {
  if (!ir_poll_.heard || inbox_.empty()) {
    return;
  }
  ir_poll_.heard(now, inbox_, kept);
  inbox_.clear();
}

} // namespace adea::hal
