#pragma once
// The robot's SPI driver: every 40 ms, one exchange with the e-puck through hal::SpiBus: the wheel
// speeds chosen from the previous frame go out, a new sensor frame comes in, and the instantiated
// controller turns it into the next wheel speeds (one cycle of latency, as on the real link).
// Before the first instantiation the wheels stand still. On a bus whose world makes the exchanges
// at its own ticks (SpiBus::exchange_at_world_ticks) the driver keeps no timer: the same work,
// inside the world's tick event.
//
// It also measures each instantiation in the world (InstantiationMeter): the paper's fitness from
// what the robot knows itself, the controller's wheel commands and the frames it drove by, and,
// where the frames carry it, the world's truth about the body (contacts, distance). One
// proto::InstantiationRecord per instantiation goes to the observer when the next one begins (or
// at EndInstantiation, the end of the run); under ga.grounding the GA ends it itself
// (EndInstantiationRequest) and reports it.
#include <array>
#include <memory>
#include <optional>

#include "adea/hal.pb.h"
#include "adea/records.pb.h"
#include "adea/robot.pb.h"
#include "adea/sim_config.pb.h"
#include "adea/world_config.pb.h"
#include "hal/frame.hpp"
#include "hal/spi_bus.hpp"
#include "runtime/actor.hpp"
#include "runtime/time.hpp"
#include "sim/controller.hpp"
#include "sim/epuck.hpp"
#include "sim/fitness.hpp"
#include "sim/model.hpp"

namespace adea::robot {

struct SpiDriverConfig {
  std::shared_ptr<hal::SpiBus> bus;
  // The robot reads its sensors as its embedded model does (sim::activation_of_raw).
  // Defaults: the .proto's (sim.activation_full_scale_raw, sim.motor_bias,
  // world.max_wheel_speed_steps_s, world.tick_s).
  float activation_full_scale_raw =
      proto::SimConfig::default_instance().activation_full_scale_raw();
  float motor_bias = proto::SimConfig::default_instance().motor_bias();
  int max_wheel_speed_steps_s = proto::WorldConfig::default_instance().max_wheel_speed_steps_s();
  runtime::Duration period = runtime::from_seconds(proto::WorldConfig::default_instance().tick_s());
  std::uint32_t robot = 0;
  sim::FitnessReading fitness = sim::Model{}.fitness; // the model's reading (sim.fitness)
  runtime::ActorRef observer;                         // gets the InstantiationRecords; may be empty
};

// The controller's inputs x1..x6 from one frame: each input sensor's raw reading (0 where the
// frame has none) activated by the embedded model's own formula, so that a genome meets on the
// robot the inputs it was evolved on, to the bit.
std::array<float, sim::epuck::kControllerInputs> frame_activations(const hal::Frame& frame,
                                                                   float full_scale_raw);

// What the controller makes of one frame.
struct DriveStep {
  hal::MotorSpeeds command;    // in motor steps per second
  sim::WheelCommand wheels;    // the controller's outputs, [-1, 1] of full speed
  float max_activation = 0.0f; // of its 6 inputs, as the embedded model's p reads them
};
DriveStep drive_step(const sim::Genome& genome, const hal::Frame& frame,
                     const SpiDriverConfig& config);
// The wheel command alone.
proto::MotorCommand drive(const sim::Genome& genome, const hal::Frame& frame,
                          const SpiDriverConfig& config);

// One instantiation's measurement, apart from the actor so that it is testable. V, dv and p are
// the averages over the SPI cycles driven (each cycle: the wheel commands the controller chose
// from that cycle's frame, and that frame's most active input); F is read as the embedded model
// reads it (sim/fitness.hpp), over those cycles. The world's part is the difference of the truth
// in the last frame driven by and in the last frame before the first one: known only if every
// one of those frames carried it and its counters did not go back (a restarted world).
class InstantiationMeter {
public:
  // `before`: the truth of the last frame received before the instantiation, if any.
  InstantiationMeter(const proto::Instantiate& what, std::uint32_t robot, double t_start_s,
                     sim::FitnessReading reading, const hal::Truth* before);
  void cycle(const DriveStep& step, const hal::Frame& frame);
  proto::InstantiationRecord finish(double t_end_s) const;

private:
  proto::InstantiationRecord record_;
  sim::FitnessReading reading_;
  sim::FitnessAccumulator fitness_;
  std::uint64_t cycles_ = 0;
  std::optional<hal::Truth> before_, last_;
  bool truth_known_ = true;
};

class SpiDriver : public runtime::Actor {
public:
  explicit SpiDriver(SpiDriverConfig config);
  ~SpiDriver() override;
  void started(runtime::Context& ctx) override;

private:
  // One exchange on the driver's own timer.
  void cycle();
  // One exchange's work, however it was made: returns the command sent in it (chosen from the
  // previous frame) and chooses the next one from `frame`.
  hal::MotorSpeeds exchanged(const hal::Frame& frame);
  // The open instantiation's record, ended now (cycles 0 if none is open).
  proto::InstantiationRecord end_instantiation(runtime::Context& ctx);

  SpiDriverConfig config_;
  std::optional<sim::Genome> genome_;
  hal::MotorSpeeds next_command_;
  std::optional<InstantiationMeter> meter_;
  std::optional<hal::Truth> last_truth_; // of the last frame received
  bool world_driven_ = false;            // exchanges made by the world (SpiBus)
};

} // namespace adea::robot
