#pragma once
// The virtual backends' meeting point with the world: one port per robot body, written by the
// robot's SpiBus and IrLink on one side and by the world on the other. A mutex makes it safe when
// the real clock runs actors on several threads; under the virtual clock every access comes from
// the one event-loop thread in a deterministic order.
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "adea/hal.pb.h"
#include "hal/ir_link.hpp"
#include "hal/spi_bus.hpp"

namespace adea::hal {

struct TimedPacket {
  double sent_at_s = 0.0;
  proto::GenePacket packet;
};

class VirtualPort {
public:
  // Robot side.
  proto::SensorFrame exchange(const proto::MotorCommand& command);
  void transmit(double now_s, const proto::GenePacket& packet);
  void take_received(std::vector<proto::GenePacket>& out);

  // World side.
  proto::MotorCommand command() const;
  void publish_frame(proto::SensorFrame frame);
  void take_transmitted(std::vector<TimedPacket>& out);
  void deliver(const proto::GenePacket& packet);

private:
  mutable std::mutex mutex_;
  proto::MotorCommand command_;
  proto::SensorFrame frame_;
  std::vector<TimedPacket> outbox_;
  std::vector<proto::GenePacket> inbox_;
};

class VirtualSpiBus : public SpiBus {
public:
  explicit VirtualSpiBus(std::shared_ptr<VirtualPort> port) : port_(std::move(port)) {}
  proto::SensorFrame exchange(const proto::MotorCommand& command) override {
    return port_->exchange(command);
  }

private:
  std::shared_ptr<VirtualPort> port_;
};

class VirtualIrLink : public IrLink {
public:
  // `now_s` tells the sending instant (the runtime's clock), which the medium needs for air time.
  VirtualIrLink(std::shared_ptr<VirtualPort> port, std::function<double()> now_s)
      : port_(std::move(port)), now_s_(std::move(now_s)) {}
  void send(const proto::GenePacket& packet) override { port_->transmit(now_s_(), packet); }
  void receive(std::vector<proto::GenePacket>& out) override { port_->take_received(out); }

private:
  std::shared_ptr<VirtualPort> port_;
  std::function<double()> now_s_;
};

} // namespace adea::hal
