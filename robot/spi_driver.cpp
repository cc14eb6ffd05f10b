#include "robot/spi_driver.hpp"

#include <algorithm>
#include <cmath>

#include "robot/genome_codec.hpp"
#include "runtime/runtime.hpp"
#include "sim/evaluation.hpp"

namespace adea::robot {

std::array<float, sim::epuck::kControllerInputs> frame_activations(const hal::Frame& frame,
                                                                   float full_scale_raw) {
  std::array<float, sim::epuck::kControllerInputs> activation{};
  for (int k = 0; k < sim::epuck::kControllerInputs; ++k) {
    const auto sensor = static_cast<std::uint32_t>(sim::epuck::kInputSensorIndex[k]);
    const float raw = sensor < frame.readings ? static_cast<float>(frame.proximity[sensor]) : 0.0f;
    activation[static_cast<std::size_t>(k)] = sim::activation_of_raw(raw, full_scale_raw);
  }
  return activation;
}

DriveStep drive_step(const sim::Genome& genome, const hal::Frame& frame,
                     const SpiDriverConfig& config) {
  const auto activation = frame_activations(frame, config.activation_full_scale_raw);
  DriveStep out;
  for (const float a : activation) {
    out.max_activation = std::max(out.max_activation, a);
  }
  out.wheels = sim::run_controller(genome, activation.data(), config.motor_bias);
  out.command.left_steps_s =
      static_cast<std::int32_t>(std::lround(out.wheels.left * config.max_wheel_speed_steps_s));
  out.command.right_steps_s =
      static_cast<std::int32_t>(std::lround(out.wheels.right * config.max_wheel_speed_steps_s));
  return out;
}

proto::MotorCommand drive(const sim::Genome& genome, const hal::Frame& frame,
                          const SpiDriverConfig& config) {
  return hal::to_proto(drive_step(genome, frame, config).command);
}

InstantiationMeter::InstantiationMeter(const proto::Instantiate& what, std::uint32_t robot,
                                       double t_start_s, sim::FitnessReading reading,
                                       const hal::Truth* before)
    : reading_(reading), fitness_(reading) {
  record_.set_robot(robot);
  record_.set_generation(what.generation());
  *record_.mutable_genome() = what.genome();
  record_.set_t_start_s(t_start_s);
  record_.set_embedded_utility(what.embedded_utility());
  if (before != nullptr) {
    before_ = *before;
  }
}

void InstantiationMeter::cycle(const DriveStep& step, const hal::Frame& frame) {
  fitness_.add_step(step.wheels.left, step.wheels.right, step.max_activation);
  ++cycles_;
  if (frame.has_truth) {
    last_ = frame.truth;
  } else {
    truth_known_ = false;
  }
}

proto::InstantiationRecord InstantiationMeter::finish(double t_end_s) const {
  proto::InstantiationRecord r = record_;
  r.set_t_end_s(t_end_s);
  r.set_cycles(cycles_);
  if (cycles_ > 0) {
    const auto total = static_cast<std::uint32_t>(std::min<std::uint64_t>(cycles_, UINT32_MAX));
    const sim::FitnessTerms t = fitness_.averages(total);
    r.set_world_v(t.V);
    r.set_world_dv(t.dv);
    r.set_world_p(t.p);
    r.set_world_fitness(fitness_.utility(reading_, total));
  }
  const hal::Truth from = before_ ? *before_ : hal::Truth{};
  if (truth_known_ && last_ && last_->contacts >= from.contacts &&
      last_->contact_ticks >= from.contact_ticks && last_->distance_mm >= from.distance_mm) {
    r.set_has_world(true);
    r.set_world_contacts(last_->contacts - from.contacts);
    r.set_world_contact_ticks(last_->contact_ticks - from.contact_ticks);
    r.set_distance_mm(last_->distance_mm - from.distance_mm);
  }
  return r;
}

SpiDriver::SpiDriver(SpiDriverConfig config) : config_(std::move(config)) {
  on<proto::Instantiate>([this](proto::Instantiate&& m, runtime::Context& ctx) {
    if (meter_ && config_.observer) {
      ctx.send(config_.observer, end_instantiation(ctx));
    }
    genome_ = from_msg(m.genome());
    meter_.emplace(m, config_.robot, runtime::to_seconds(ctx.now()), config_.fitness,
                   last_truth_ ? &*last_truth_ : nullptr);
  });
  on<proto::EndInstantiationRequest>(
      [this](proto::EndInstantiationRequest&&, runtime::Context& ctx) {
        ctx.reply(end_instantiation(ctx)); // the genome drives on until the next Instantiate
      });
  on<proto::EndInstantiation>([this](proto::EndInstantiation&&, runtime::Context& ctx) {
    proto::InstantiationRecord r = end_instantiation(ctx);
    r.set_final(true);
    if (config_.observer) {
      ctx.send(config_.observer, std::move(r));
    }
  });
}

SpiDriver::~SpiDriver() {
  if (world_driven_) {
    config_.bus->exchange_at_world_ticks({}); // the world must not call a driver that is gone
  }
}

void SpiDriver::started(runtime::Context& ctx) {
  world_driven_ = config_.bus->exchange_at_world_ticks(
      [this](const hal::Frame& frame) { return exchanged(frame); });
  if (!world_driven_) {
    ctx.every(config_.period, [this](runtime::Context&) { cycle(); });
  }
}

proto::InstantiationRecord SpiDriver::end_instantiation(runtime::Context& ctx) {
  proto::InstantiationRecord r;
  r.set_robot(config_.robot);
  if (meter_) {
    r = meter_->finish(runtime::to_seconds(ctx.now()));
    meter_.reset();
  }
  return r;
}

void SpiDriver::cycle() {
  exchanged(hal::frame_of(config_.bus->exchange(hal::to_proto(next_command_))));
}

hal::MotorSpeeds SpiDriver::exchanged(const hal::Frame& frame) {
  const hal::MotorSpeeds sent = next_command_;
  if (genome_) {
    const DriveStep step = drive_step(*genome_, frame, config_);
    next_command_ = step.command;
    if (meter_) {
      meter_->cycle(step, frame);
    }
  }
  if (frame.has_truth) {
    last_truth_ = frame.truth;
  } else {
    last_truth_.reset();
  }
  return sent;
}

} // namespace adea::robot
