#pragma once
// The infra-red medium between the bodies of a world, as a pure model: what is on the air, and
// who hears it. A packet takes the gene's air time from the instant it was sent; it is delivered
// at the first deliver() at or after its end to every robot whose centre is then within
// ir_range_mm of the sender's, unless that robot is itself transmitting at that instant (a robot
// that is sending does not hear: libIrcom) or the packet is lost (ir_loss_probability, drawn per
// receiver from the stream (seed, receiver, ir_loss, packet number)).
//
// It knows nothing of ports, actors or sockets: the world (in-process or TCP) hands it what each
// robot transmitted and carries the deliveries to the receivers.
#include <cstdint>
#include <deque>
#include <vector>

#include "adea/hal.pb.h"
#include "sim/world_physics.hpp"

namespace adea::sim {

// One packet heard: who hears it, and the packet (its sender set by the medium).
struct IrDelivery {
  std::uint32_t receiver = 0;
  proto::GenePacket packet;
};

class IrMedium {
public:
  IrMedium(const WorldParams& params, std::uint64_t seed, std::uint32_t robots);
  // `sender` put `packet` on the air at `sent_at_s`. Whatever sender the packet claims, the
  // medium records the true one. Calls must come in time order per sender.
  void transmitted(std::uint32_t sender, double sent_at_s, const proto::GenePacket& packet);
  // Every packet whose air time has ended by `now_s`, heard by the bodies' current positions,
  // appended to `out` in order of (end of air time, order of transmission), receivers by id.
  void deliver(double now_s, const WorldPhysics& world, std::vector<IrDelivery>& out);

  std::uint64_t delivered() const { return delivered_; }
  std::uint64_t lost() const { return lost_; }
  std::uint64_t deaf() const { return deaf_; }

private:
  // A packet on the air, as the queue orders it; its content waits in packets_.
  struct InFlight {
    double start_s, end_s;
    std::uint32_t sender;
    std::uint64_t number; // in order of transmission: the tie-break that keeps delivery ordered
  };
  // std::push_heap's "less" for a queue whose top is the first by (end, number).
  static bool later(const InFlight& a, const InFlight& b) {
    return a.end_s > b.end_s || (a.end_s == b.end_s && a.number > b.number);
  }
  struct AirTime {
    double start_s, end_s;
  };
  bool transmitting(std::uint32_t robot, double at_s) const;
  void forget_before(double horizon_s);
  void deliver_one(const InFlight& f, const WorldPhysics& world, std::vector<IrDelivery>& out);

  float range_mm_;
  double air_time_s_;
  float loss_;
  std::uint64_t seed_;
  // A heap with the first by (end, number) on top: a tick gathers several senders' packets robot
  // by robot, so they arrive out of order, and a sorted insertion cost a move of every later
  // packet (quadratic in a swarm's packets on the air).
  std::vector<InFlight> in_flight_;
  // The packets by number from packets_base_ on, each dropped from the front once it and those
  // before it are delivered: a packet moves into place once and out once.
  struct Stored {
    proto::GenePacket packet;
    bool delivered = false;
  };
  std::deque<Stored> packets_;
  std::uint64_t packets_base_ = 0;
  std::vector<std::deque<AirTime>> recent_; // per robot: its packets still on air or just off
  std::uint64_t next_number_ = 0;
  std::uint64_t delivered_ = 0, lost_ = 0, deaf_ = 0;
  std::vector<std::uint32_t> neighbours_; // deliver()'s scratch
};

} // namespace adea::sim
