#pragma once
// The virtual backends' meeting point with the world: one port per robot body, written by the
// robot's SpiBus and IrLink on one side and by the world on the other.
//
// Two ways to be driven. A port made `world_drives` (the in-process world under the virtual
// clock) takes its robot's exchange and IR poll (SpiBus::exchange_at_world_ticks,
// IrLink::poll_at_world_ticks) and runs them inside the world's tick: one event per tick for
// every robot, plain structs, no lock (every access comes from the one event-loop thread).
// Otherwise (the TCP world server's ports, a real-clock swarm) the robot's drivers keep their own
// timers and exchange through the port's buffers, under a mutex, since the real clock runs
// actors on several threads.
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "adea/hal.pb.h"
#include "hal/frame.hpp"
#include "hal/ir_link.hpp"
#include "hal/spi_bus.hpp"

namespace adea::hal {

class VirtualPort {
public:
  explicit VirtualPort(bool world_drives = false) : world_drives_(world_drives) {}

  // Robot side.
  proto::SensorFrame exchange(const proto::MotorCommand& command);
  void transmit(double now_s, const proto::GenePacket& packet);
  void take_received(std::vector<proto::GenePacket>& out);
  // false unless the port is world_drives (see above). Empty: detach.
  bool attach_exchange(WorldExchange exchange);
  bool attach_ir_poll(WorldIrPoll poll);

  // World side.
  proto::MotorCommand command() const;
  MotorSpeeds speeds() const;
  void publish_frame(proto::SensorFrame frame);
  // This tick's frame: exchanged with the attached driver (whose answer is the next command()),
  // or kept for the robot's next exchange().
  void publish(const Frame& frame);
  // The attached transceiver's packets begun by `now` join what transmit() queued.
  void run_transmissions(std::chrono::nanoseconds now);
  void take_transmitted(std::vector<TimedPacket>& out);
  void deliver(const proto::GenePacket& packet);
  // Hands what deliver() queued to the attached transceiver, which appends the receptions it
  // kept to `kept`; without one, it stays for take_received().
  void run_receptions(std::chrono::nanoseconds now, proto::ReceptionBatch& kept);

private:
  // The mutex, except on a world-driven port (one thread).
  std::unique_lock<std::mutex> guard() const {
    return world_drives_ ? std::unique_lock<std::mutex>() : std::unique_lock<std::mutex>(mutex_);
  }

  const bool world_drives_;
  mutable std::mutex mutex_;
  MotorSpeeds command_;
  proto::SensorFrame frame_;
  std::vector<TimedPacket> outbox_;
  std::vector<proto::GenePacket> inbox_;
  WorldExchange exchange_;
  WorldIrPoll ir_poll_;
};

class VirtualSpiBus : public SpiBus {
public:
  explicit VirtualSpiBus(std::shared_ptr<VirtualPort> port) : port_(std::move(port)) {}
  proto::SensorFrame exchange(const proto::MotorCommand& command) override {
    return port_->exchange(command);
  }
  bool exchange_at_world_ticks(WorldExchange exchange) override {
    return port_->attach_exchange(std::move(exchange));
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
  bool poll_at_world_ticks(WorldIrPoll poll) override {
    return port_->attach_ir_poll(std::move(poll));
  }

private:
  std::shared_ptr<VirtualPort> port_;
  std::function<double()> now_s_;
};

} // namespace adea::hal
