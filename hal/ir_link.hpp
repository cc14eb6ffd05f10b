#pragma once
// The seam to the infra-red transceiver (libIrcom on a real e-puck): send one gene packet, and
// collect what was received since the last call. Backends: virtual (the world's IR medium), the
// spidev frame's IR words, a TCP world's medium, none (SilentIrLink: a Pi-puck's e-puck2).
#include <chrono>
#include <functional>
#include <vector>

#include "adea/hal.pb.h"
#include "adea/records.pb.h"

namespace adea::hal {

// A gene packet and the instant its transmission began (seconds on the run's clock).
struct TimedPacket {
  double sent_at_s = 0.0;
  proto::GenePacket packet;
};

// The transceiver's work as a world that runs it at its own ticks does it (IrLink's
// poll_at_world_ticks). `now` is the world's instant, on the runtime's clock.
struct WorldIrPoll {
  // Appends every packet whose transmission began by `now`, in order, with its instant.
  std::function<void(std::chrono::nanoseconds now, std::vector<TimedPacket>& out)> transmitted;
  // Takes the packets heard by `now` (in arrival order) and appends the records of those it kept.
  std::function<void(std::chrono::nanoseconds now, const std::vector<proto::GenePacket>& heard,
                     proto::ReceptionBatch& kept)>
      heard;
};

class IrLink {
public:
  virtual ~IrLink() = default;
  // Starts transmitting one packet; it occupies the transmitter for its air time.
  virtual void send(const proto::GenePacket& packet) = 0;
  // Appends every packet received since the last call, in arrival order, to `out`.
  virtual void receive(std::vector<proto::GenePacket>& out) = 0;
  // As SpiBus::exchange_at_world_ticks: a backend whose world polls the transceiver at each of
  // its ticks takes `poll` and returns true; the transceiver then keeps no timer of its own and
  // neither sends nor receives through send()/receive(). Empty: detach. Default: false.
  virtual bool poll_at_world_ticks(WorldIrPoll poll) {
    (void)poll;
    return false;
  }
};

} // namespace adea::hal
