#pragma once
// The robot's infra-red transceiver (the paper, II-D). Once the robot has instantiated a genome it
// broadcasts it continuously, gene by gene (index, value), one gene every gene_period (re-phased at
// each later instantiation: the next gene one gene_period after it); before
// that it neither sends nor collects ("when this has occurred once, the robot is henceforth able
// to collect"). It keeps one collected genome: each gene heard overwrites the value at its index.
// When the GA asks (CollectRequest) it answers with that genome, the genes never heard filled
// from the robot's own instantiated genome, whether any gene arrived since the last answer, and
// for each gene the robot it was last heard from and when (the lineage's record of transfers).
//
// On a link whose world polls it at its own ticks (IrLink::poll_at_world_ticks: the in-process
// world under the virtual clock) it keeps no timers: its genes' sending instants follow the same
// schedule (one every gene_period from the instantiation's phase), and the world takes, at each
// tick, those begun by then, and hands it what was heard; the receptions it keeps go back to the
// world, which sends the tick's together. A gene due at the very instant of a later
// instantiation is not sent (on a timer it was cancelled or not, by the order of two events at
// one instant).
#include <array>
#include <memory>
#include <optional>

#include "adea/robot.pb.h"
#include "hal/ir_link.hpp"
#include "runtime/actor.hpp"
#include "runtime/time.hpp"
#include "sim/controller.hpp"

namespace adea::robot {

struct IrTransceiverConfig {
  std::uint32_t robot = 0;
  std::shared_ptr<hal::IrLink> link;
  runtime::Duration gene_period = std::chrono::milliseconds(124);
  runtime::Duration receive_poll = std::chrono::milliseconds(40);
  runtime::ActorRef recorder; // gets a proto::Reception per gene kept; may be empty
};

// The collected genome and its bookkeeping, apart from the actor so that the rule is testable.
class CollectedGenome {
public:
  struct HeardFrom {
    std::uint32_t sender = 0;
    double t_s = 0.0;
    bool operator==(const HeardFrom&) const = default;
  };

  // `value` at `index`, heard from `sender` at `t_s`.
  void hear(std::uint32_t index, float value, std::uint32_t sender, double t_s);
  bool any_new() const { return any_new_; }
  int genes_heard() const;
  // Who the gene at `index` was last heard from, and when; nullopt if never heard.
  std::optional<HeardFrom> heard_from(int index) const;
  // Never-heard genes from `own`; clears any_new.
  sim::Genome take(const sim::Genome& own);

private:
  std::array<float, sim::kGenomeLength> value_{};
  std::array<std::optional<HeardFrom>, sim::kGenomeLength> from_{};
  bool any_new_ = false;
};

class IrTransceiver : public runtime::Actor {
public:
  explicit IrTransceiver(IrTransceiverConfig config);
  ~IrTransceiver() override;
  void started(runtime::Context& ctx) override;

private:
  // On its own timers: the next gene on the link, what the link received.
  void transmit_next();
  void receive(runtime::Context& ctx);
  // The next gene's packet, the cursor moved on.
  proto::GenePacket next_packet();
  // What the transceiver keeps of `heard` at `now_s`, with a record each into `kept` if it has
  // a recorder.
  void hear(double now_s, const std::vector<proto::GenePacket>& heard, proto::ReceptionBatch& kept);
  // World-polled: the genes scheduled before (or, inclusive, by) `t`, into pending_.
  void schedule_until(runtime::Time t, bool inclusive);

  IrTransceiverConfig config_;
  std::optional<sim::Genome> instantiated_;
  std::uint32_t cursor_ = 0;
  runtime::TimerId broadcast_ = 0;
  CollectedGenome collected_;
  std::vector<proto::GenePacket> received_;
  bool world_polled_ = false;
  std::optional<runtime::Time> next_send_; // world-polled: the next gene's instant, if any
  std::vector<hal::TimedPacket> pending_;  // world-polled: sent, not yet taken by the world
};

} // namespace adea::robot
