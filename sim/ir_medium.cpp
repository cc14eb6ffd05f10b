#include "sim/ir_medium.hpp"

#include <algorithm>

#include "sim/rng.hpp"

namespace adea::sim {

IrMedium::IrMedium(const WorldParams& params, std::uint64_t seed, std::uint32_t robots)
    : range_mm_(params.ir_range_mm), air_time_s_(params.ir_gene_air_time_s),
      loss_(params.ir_loss_probability), seed_(seed), recent_(robots) {}

void IrMedium::transmitted(std::uint32_t sender, double sent_at_s,
                           const proto::GenePacket& packet) {
  const InFlight f{sent_at_s, sent_at_s + air_time_s_, sender, next_number_++};
  recent_[sender].push_back({f.start_s, f.end_s});
  in_flight_.push_back(f);
  std::push_heap(in_flight_.begin(), in_flight_.end(), later);
  packets_.push_back({packet, false});
  packets_.back().packet.set_sender(sender);
}

bool IrMedium::transmitting(std::uint32_t robot, double at_s) const {
  for (const auto& f : recent_[robot]) {
    if (f.start_s <= at_s && at_s <= f.end_s) {
      return true;
    }
  }
  return false;
}

void IrMedium::deliver(double now_s, const WorldPhysics& world, std::vector<IrDelivery>& out) {
  while (!in_flight_.empty() && in_flight_.front().end_s <= now_s) {
    std::pop_heap(in_flight_.begin(), in_flight_.end(), later);
    const InFlight f = in_flight_.back();
    in_flight_.pop_back();
    deliver_one(f, world, out);
  }
  forget_before(in_flight_.empty() ? now_s : in_flight_.front().start_s);
}

void IrMedium::deliver_one(const InFlight& f, const WorldPhysics& world,
                           std::vector<IrDelivery>& out) {
  Stored& stored = packets_[static_cast<std::size_t>(f.number - packets_base_)];
  world.neighbours(f.sender, range_mm_, neighbours_);
  for (const std::uint32_t receiver : neighbours_) {
    if (transmitting(receiver, f.end_s)) {
      ++deaf_;
      continue;
    }
    Rng rng(derive_seed(seed_, receiver, StreamPurpose::ir_loss, f.number));
    if (rng.uniform01() < loss_) {
      ++lost_;
      continue;
    }
    out.push_back({receiver, stored.packet});
    ++delivered_;
  }
  stored.delivered = true;
  while (!packets_.empty() && packets_.front().delivered) {
    packets_.pop_front();
    ++packets_base_;
  }
}

// Forgets what can no longer make anyone deaf: every air time that ended before `horizon_s`, the
// start of the oldest packet still in flight.
void IrMedium::forget_before(double horizon_s) {
  for (auto& r : recent_) {
    while (!r.empty() && r.front().end_s < horizon_s) {
      r.pop_front();
    }
  }
}

} // namespace adea::sim
