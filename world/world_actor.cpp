#include "world/world_actor.hpp"

#include <stdexcept>

#include "adea/records.pb.h"
#include "runtime/runtime.hpp"

namespace adea::world {

WorldActor::WorldActor(WorldActorConfig config)
    : config_(std::move(config)), physics_(config_.params, config_.robots, config_.seed),
      // Without a recorder nothing would take the record's batches.
      record_(WorldRecordOptions{config_.recorder ? config_.poses_every : 0,
                                 WorldRecordOptions{}.block_samples,
                                 runtime::to_seconds(runtime::from_seconds(config_.params.tick_s))},
              physics_),
      medium_(config_.params, config_.seed, config_.robots), commands_(config_.robots) {
  if (config_.ports.size() != config_.robots) {
    throw std::invalid_argument("WorldActor: one port per robot is needed");
  }
  on<proto::FlushWorldRecord>([this](proto::FlushWorldRecord&&, runtime::Context& ctx) {
    record_.finish();
    ctx.send(ctx.sender(), record_.take());
  });
}

void WorldActor::started(runtime::Context& ctx) {
  if (config_.recorder) {
    ctx.send(config_.recorder, proto::WorldRecordStarted{});
  }
  ctx.every(runtime::from_seconds(config_.params.tick_s), [this](runtime::Context& c) { tick(c); });
}

void WorldActor::tick(runtime::Context& ctx) {
  const runtime::Time now = ctx.now();
  const double now_s = runtime::to_seconds(now);
  read_commands(config_.ports, commands_);
  physics_.step(commands_);
  if (record_.observe(now_s, physics_) && config_.recorder) {
    ctx.send(config_.recorder, record_.take());
  }
  carrier_.run_transmissions(now, config_.ports);
  for (std::uint32_t i = 0; i < config_.robots; ++i) {
    hal::Frame frame = sensed_frame(physics_, i);
    frame.has_truth = true;
    frame.truth = hal::truth_of(record_.truth(i));
    config_.ports[i]->publish(frame); // a world-driven robot's SPI exchange happens here
  }
  carrier_.collect(config_.ports, medium_);
  carrier_.deliver(now_s, physics_, medium_, config_.ports);
  carrier_.run_receptions(now, config_.ports, kept_);
  if (kept_.receptions_size() > 0 && config_.recorder) { // one message for the tick's receptions
    ctx.send(config_.recorder, std::move(kept_));        // cleared at the next tick
  }
  if (config_.on_tick) {
    config_.on_tick(now_s, physics_, carrier_.delivered());
  }
}

} // namespace adea::world
