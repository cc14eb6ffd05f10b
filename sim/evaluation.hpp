#pragma once
// One embedded evaluation (the paper, section II-D): the genome is cloned onto model.clones robots
// at random non-overlapping poses in the arena, which then run model.evaluation_steps steps of
// model.step_s, stopped at the first collision (robot-wall or robot-robot). The genome's utility
// is the lowest of the clones' utilities. A pure function of (model, genome, seed).
#include <cstdint>
#include <vector>

#include "sim/controller.hpp"
#include "sim/fitness.hpp"
#include "sim/kinematics.hpp"
#include "sim/model.hpp"
#include "sim/rng.hpp"

namespace adea::sim {

enum class AbortCause { none, wall, robot };
const char* to_string(AbortCause cause);

struct RobotOutcome {
  FitnessTerms terms; // V, dv, p averaged over the full evaluation length
  float utility = 0.0f;
};

struct EvaluationResult {
  float utility = 0.0f; // the lowest of the robots' utilities
  std::uint32_t steps_run = 0;
  bool aborted = false;
  AbortCause cause = AbortCause::none;
  int robot_a = -1; // the robot that hit the wall, or the first of the pair that collided
  int robot_b = -1; // the second of the pair (robot-robot only)
  std::vector<RobotOutcome> robots;
};

// What an observer sees of one step: the poses at its start, the readings taken there and the
// wheel commands the controller chose (arrays of `count`).
struct StepView {
  std::uint32_t step;
  int count;
  const Pose* poses;
  const float (*distances_mm)[epuck::kControllerInputs]; // kNothingSeen when nothing in view
  const float (*activations)[epuck::kControllerInputs];
  const WheelCommand* commands;
};

class EvaluationObserver {
public:
  virtual ~EvaluationObserver() = default;
  virtual void on_step(const StepView& view) = 0;
};

// Random start poses: uniform in the disc that keeps start_clearance_mm from the wall, at least
// 2 body radii + start_clearance_mm apart, headings uniform. Draws from `rng`.
void place_clones(const Model& model, Rng& rng, Pose* poses);

// Activation in [0, 1] of a sensor that sees something at `distance_mm` (kNothingSeen: nothing),
// with the model's uniform noise of +-sensor_noise_raw raw counts drawn from `rng`.
float sensor_activation(const Model& model, float distance_mm, Rng& rng);
// The same with the noise's uniform draw `u` in [0, 1) given.
float sensor_activation(const Model& model, float distance_mm, float u);

// result.robots and result.utility (the lowest robot's) from the clones' accumulators, which ran
// for model.clones robots.
void set_outcomes(const Model& model, const FitnessAccumulator* fitness, EvaluationResult& result);

EvaluationResult evaluate_genome(const Model& model, const Genome& genome, std::uint64_t seed,
                                 EvaluationObserver* observer = nullptr);

} // namespace adea::sim
