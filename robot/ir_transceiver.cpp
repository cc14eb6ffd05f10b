#include "robot/ir_transceiver.hpp"

#include <chrono>
#include <cmath>
#include <iterator>

#include "adea/records.pb.h"
#include "robot/genome_codec.hpp"
#include "runtime/runtime.hpp"

namespace adea::robot {

void CollectedGenome::hear(std::uint32_t index, float value, std::uint32_t sender, double t_s) {
  value_[index] = value;
  from_[index] = HeardFrom{sender, t_s};
  any_new_ = true;
}

int CollectedGenome::genes_heard() const {
  int n = 0;
  for (const auto& f : from_) {
    n += f ? 1 : 0;
  }
  return n;
}

std::optional<CollectedGenome::HeardFrom> CollectedGenome::heard_from(int index) const {
  return from_.at(static_cast<std::size_t>(index));
}

sim::Genome CollectedGenome::take(const sim::Genome& own) {
  sim::Genome g = own;
  for (int i = 0; i < sim::kGenomeLength; ++i) {
    if (from_[i]) {
      g[i] = value_[i];
    }
  }
  any_new_ = false;
  return g;
}

IrTransceiver::IrTransceiver(IrTransceiverConfig config) : config_(std::move(config)) {
  on<proto::Instantiate>([this](proto::Instantiate&& m, runtime::Context& ctx) {
    const bool first = !instantiated_;
    if (world_polled_) {
      schedule_until(ctx.now(), /*inclusive=*/false); // the genes sent before this instant
    }
    instantiated_ = from_msg(m.genome());
    if (world_polled_) {
      // The same phases as on the timers below: the first gene now, or one gene_period on.
      next_send_ = first ? ctx.now() : ctx.now() + config_.gene_period;
      return;
    }
    if (first) {
      // Broadcasting starts with the first instantiation, so each robot's transmit phase is set by
      // when its first generation ended: robots do not transmit in lockstep.
      transmit_next();
      broadcast_ = ctx.every(config_.gene_period, [this](runtime::Context&) { transmit_next(); });
      return;
    }
    // Every later instantiation re-phases the broadcast: the next gene goes one gene_period from
    // now (so never while the last one may still be on air), then one every gene_period. With a
    // phase fixed for the whole run, two robots whose phases differ by less than a gene's air
    // time would be deaf to each other's genes forever (a robot that is sending does not hear):
    // every pair would exchange genes in one direction only.
    ctx.cancel(broadcast_);
    broadcast_ = ctx.after(config_.gene_period, [this](runtime::Context& c) {
      transmit_next();
      broadcast_ = c.every(config_.gene_period, [this](runtime::Context&) { transmit_next(); });
    });
  });
  on<proto::CollectRequest>([this](proto::CollectRequest&&, runtime::Context& ctx) {
    if (!world_polled_) {
      receive(ctx); // what has arrived up to this instant counts (a world-polled one has it)
    }
    proto::CollectedGenome answer;
    answer.set_any_new(collected_.any_new());
    answer.set_genes_heard(static_cast<std::uint32_t>(collected_.genes_heard()));
    for (int i = 0; i < sim::kGenomeLength; ++i) {
      auto* source = answer.add_sources();
      if (const auto from = collected_.heard_from(i)) {
        source->set_heard(true);
        source->set_sender(from->sender);
        source->set_t_s(from->t_s);
      }
    }
    if (instantiated_) {
      *answer.mutable_genome() = to_msg(collected_.take(*instantiated_));
    }
    ctx.reply(std::move(answer));
  });
}

IrTransceiver::~IrTransceiver() {
  if (world_polled_) {
    config_.link->poll_at_world_ticks({}); // the world must not call a transceiver that is gone
  }
}

void IrTransceiver::started(runtime::Context& ctx) {
  hal::WorldIrPoll poll;
  poll.transmitted = [this](runtime::Time now, std::vector<hal::TimedPacket>& out) {
    schedule_until(now, /*inclusive=*/true);
    out.insert(out.end(), std::make_move_iterator(pending_.begin()),
               std::make_move_iterator(pending_.end()));
    pending_.clear();
  };
  poll.heard = [this](runtime::Time now, const std::vector<proto::GenePacket>& heard,
                      proto::ReceptionBatch& kept) { hear(runtime::to_seconds(now), heard, kept); };
  world_polled_ = config_.link->poll_at_world_ticks(std::move(poll));
  if (!world_polled_) {
    ctx.every(config_.receive_poll, [this](runtime::Context& c) { receive(c); });
  }
}

proto::GenePacket IrTransceiver::next_packet() {
  proto::GenePacket packet;
  packet.set_index(cursor_);
  packet.set_value((*instantiated_)[cursor_]);
  cursor_ = (cursor_ + 1) % sim::kGenomeLength;
  return packet;
}

void IrTransceiver::transmit_next() {
  if (!instantiated_) {
    return;
  }
  config_.link->send(next_packet());
}

void IrTransceiver::schedule_until(runtime::Time t, bool inclusive) {
  if (!instantiated_) {
    return;
  }
  while (next_send_ && (*next_send_ < t || (inclusive && *next_send_ == t))) {
    pending_.push_back({runtime::to_seconds(*next_send_), next_packet()});
    *next_send_ += config_.gene_period;
  }
}

void IrTransceiver::receive(runtime::Context& ctx) {
  received_.clear();
  config_.link->receive(received_); // drained even when unheard, so that nothing piles up
  proto::ReceptionBatch kept;       // one message for the poll's receptions
  hear(runtime::to_seconds(ctx.now()), received_, kept);
  if (kept.receptions_size() > 0) {
    ctx.send(config_.recorder, std::move(kept));
  }
}

void IrTransceiver::hear(double now_s, const std::vector<proto::GenePacket>& heard,
                         proto::ReceptionBatch& kept) {
  if (!instantiated_) {
    return; // before the first instantiation nothing is collected
  }
  for (const auto& p : heard) {
    // A malformed gene is noise.
    if (p.index() >= static_cast<std::uint32_t>(sim::kGenomeLength) ||
        !(std::fabs(p.value()) <= 1.0f)) {
      continue;
    }
    collected_.hear(p.index(), p.value(), p.sender(), now_s);
    if (config_.recorder) {
      proto::Reception& r = *kept.add_receptions();
      r.set_t_s(now_s);
      r.set_sender(p.sender());
      r.set_receiver(config_.robot);
      r.set_gene_index(p.index());
      r.set_value(p.value());
    }
  }
}

} // namespace adea::robot
