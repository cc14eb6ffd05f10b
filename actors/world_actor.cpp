#include "actors/world_actor.hpp"

#include <algorithm>
#include <chrono>

#include "runtime/runtime.hpp"
#include "sim/rng.hpp"

namespace adea::actors {

IrMedium::IrMedium(const sim::WorldParams& params, std::uint64_t seed, std::uint32_t robots)
    : range_mm_(params.ir_range_mm), air_time_s_(params.ir_gene_air_time_s),
      loss_(params.ir_loss_probability), seed_(seed), recent_(robots) {}

void IrMedium::transmitted(std::uint32_t sender, const hal::TimedPacket& packet) {
  InFlight f{packet.sent_at_s, packet.sent_at_s + air_time_s_, sender, next_number_++,
             packet.packet};
  f.packet.set_sender(sender);
  recent_[sender].push_back({f.start_s, f.end_s});
  // Ordered by (end, number): one sender's packets come in time order, but a tick gathers
  // several senders' packets robot by robot.
  const auto at = std::upper_bound(
      in_flight_.begin(), in_flight_.end(), f, [](const InFlight& a, const InFlight& b) {
        return a.end_s < b.end_s || (a.end_s == b.end_s && a.number < b.number);
      });
  in_flight_.insert(at, std::move(f));
}

void IrMedium::collect(const std::vector<std::shared_ptr<hal::VirtualPort>>& ports) {
  for (std::uint32_t i = 0; i < ports.size(); ++i) {
    sent_.clear();
    ports[i]->take_transmitted(sent_);
    for (const auto& p : sent_) {
      transmitted(i, p);
    }
  }
}

bool IrMedium::transmitting(std::uint32_t robot, double at_s) const {
  for (const auto& f : recent_[robot]) {
    if (f.start_s <= at_s && at_s <= f.end_s) {
      return true;
    }
  }
  return false;
}

void IrMedium::deliver(double now_s, const sim::WorldPhysics& world,
                       const std::vector<std::shared_ptr<hal::VirtualPort>>& ports) {
  while (!in_flight_.empty() && in_flight_.front().end_s <= now_s) {
    const InFlight f = std::move(in_flight_.front());
    in_flight_.pop_front();
    world.neighbours(f.sender, range_mm_, neighbours_);
    for (const std::uint32_t receiver : neighbours_) {
      if (transmitting(receiver, f.end_s)) {
        ++deaf_;
        continue;
      }
      sim::Rng rng(sim::derive_seed(seed_, receiver, sim::StreamPurpose::ir_loss, f.number));
      if (rng.uniform01() < loss_) {
        ++lost_;
        continue;
      }
      ports[receiver]->deliver(f.packet);
      ++delivered_;
    }
  }
  // Forget what can no longer make anyone deaf: everything that ended before the oldest packet
  // still in flight started.
  const double horizon = in_flight_.empty() ? now_s : in_flight_.front().start_s;
  for (auto& r : recent_) {
    while (!r.empty() && r.front().end_s < horizon) {
      r.pop_front();
    }
  }
}

WorldActor::WorldActor(WorldActorConfig config)
    : config_(std::move(config)), physics_(config_.params, config_.robots, config_.seed),
      medium_(config_.params, config_.seed, config_.robots), commands_(config_.robots) {
  if (config_.ports.size() != config_.robots) {
    throw std::invalid_argument("WorldActor: one port per robot is needed");
  }
}

void WorldActor::started(runtime::Context& ctx) {
  ctx.every(runtime::from_seconds(config_.params.tick_s), [this](runtime::Context& c) { tick(c); });
}

void read_commands(const std::vector<std::shared_ptr<hal::VirtualPort>>& ports,
                   std::vector<sim::WheelSpeeds>& commands) {
  for (std::size_t i = 0; i < ports.size(); ++i) {
    const auto c = ports[i]->command();
    commands[i] = {c.left_steps_s(), c.right_steps_s()};
  }
}

proto::SensorFrame sense_frame(const sim::WorldPhysics& world, std::uint32_t robot) {
  const auto raw = world.sense(robot);
  proto::SensorFrame frame;
  frame.mutable_proximity()->Add(raw.begin(), raw.end());
  frame.set_sequence(world.tick());
  return frame;
}

void WorldActor::tick(runtime::Context& ctx) {
  read_commands(config_.ports, commands_);
  physics_.step(commands_);
  for (std::uint32_t i = 0; i < config_.robots; ++i) {
    config_.ports[i]->publish_frame(sense_frame(physics_, i));
  }
  medium_.collect(config_.ports);
  medium_.deliver(runtime::to_seconds(ctx.now()), physics_, config_.ports);
}

} // namespace adea::actors
