#include "sim/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/random_pose.hpp"
#include "sim/sensor_geometry.hpp"

namespace adea::sim {

const char* to_string(AbortCause cause) {
  switch (cause) {
  case AbortCause::none:
    return "none";
  case AbortCause::wall:
    return "wall";
  case AbortCause::robot:
    return "robot";
  }
  return "?";
}

void place_clones(const Model& model, Rng& rng, Pose* poses) {
  const float free_radius = model.arena_radius_mm - model.body_radius_mm - model.start_clearance_mm;
  const float min_gap = 2.0f * model.body_radius_mm + model.start_clearance_mm;
  // make_model() bounds the packing density to 1/3, where sequential random placement succeeds
  // within a handful of tries; the cap only turns an impossible case into an error.
  constexpr int kMaxTries = 100000;
  for (std::uint32_t i = 0; i < model.clones; ++i) {
    int tries = 0;
    while (true) {
      if (++tries > kMaxTries) {
        throw std::runtime_error("place_clones: no free start pose after 100000 tries");
      }
      const Vec2 p = uniform_in_disc(rng, free_radius);
      bool clear = true;
      for (std::uint32_t j = 0; j < i && clear; ++j) {
        clear = norm2(p - poses[j].position_mm) >= min_gap * min_gap;
      }
      if (clear) {
        poses[i] = {p, uniform_heading(rng)};
        break;
      }
    }
  }
}

float sensor_activation(const Model& model, float distance_mm, float u) {
  float raw = model.sensor_table.raw_at(distance_mm);
  raw += model.sensor_noise_raw * (2.0f * u - 1.0f);
  raw = std::clamp(raw, 0.0f, model.activation_full_scale_raw);
  return raw * model.activation_per_raw;
}

float sensor_activation(const Model& model, float distance_mm, Rng& rng) {
  return sensor_activation(model, distance_mm, rng.uniform01());
}

namespace {

// The first collision after a move, if any: a body past the wall, or two bodies overlapping.
// Touching is not a collision.
bool find_collision(const Model& model, const Pose* poses, int n, EvaluationResult& result) {
  const float wall = model.arena_radius_mm - model.body_radius_mm;
  const float gap = 2.0f * model.body_radius_mm;
  for (int i = 0; i < n; ++i) {
    if (norm2(poses[i].position_mm) > wall * wall) {
      result.cause = AbortCause::wall;
      result.robot_a = i;
      return true;
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (norm2(poses[i].position_mm - poses[j].position_mm) < gap * gap) {
        result.cause = AbortCause::robot;
        result.robot_a = i;
        result.robot_b = j;
        return true;
      }
    }
  }
  return false;
}

} // namespace

EvaluationResult evaluate_genome(const Model& model, const Genome& genome, std::uint64_t seed,
                                 EvaluationObserver* observer) {
  const int n = static_cast<int>(model.clones);
  Rng rng(seed);
  Pose poses[kMaxClones];
  place_clones(model, rng, poses);

  FitnessAccumulator fitness[kMaxClones];
  for (int i = 0; i < n; ++i) {
    fitness[i] = FitnessAccumulator(model.fitness);
  }
  float distances[kMaxClones][epuck::kControllerInputs];
  float activations[kMaxClones][epuck::kControllerInputs];
  WheelCommand commands[kMaxClones];
  EvaluationResult result;

  for (std::uint32_t step = 0; step < model.evaluation_steps; ++step) {
    for (int i = 0; i < n; ++i) {
      sense_distances(model, poses, n, i, distances[i]);
      float u[epuck::kControllerInputs];
      static_assert(epuck::kControllerInputs % 2 == 0);
      for (int k = 0; k < epuck::kControllerInputs; k += 2) {
        rng.uniform01_pair(u[k], u[k + 1]);
      }
      float most_active = 0.0f;
      for (int k = 0; k < epuck::kControllerInputs; ++k) {
        activations[i][k] = sensor_activation(model, distances[i][k], u[k]);
        most_active = std::max(most_active, activations[i][k]);
      }
      commands[i] = run_controller(genome, activations[i], model.motor_bias);
      fitness[i].add_step(commands[i].left, commands[i].right, most_active);
    }
    if (observer != nullptr) {
      observer->on_step({step, n, poses, distances, activations, commands});
    }
    for (int i = 0; i < n; ++i) {
      advance_pose(poses[i], commands[i].left * model.max_wheel_speed_mm_s,
                   commands[i].right * model.max_wheel_speed_mm_s, model.axle_mm, model.step_s);
    }
    result.steps_run = step + 1;
    if (find_collision(model, poses, n, result)) {
      result.aborted = true;
      break;
    }
  }

  set_outcomes(model, fitness, result);
  return result;
}

void set_outcomes(const Model& model, const FitnessAccumulator* fitness, EvaluationResult& result) {
  const std::size_t n = model.clones;
  result.robots.resize(n);
  result.utility = 1.0f;
  for (std::size_t i = 0; i < n; ++i) {
    result.robots[i].terms = fitness[i].averages(model.evaluation_steps);
    result.robots[i].utility = fitness[i].utility(model.fitness, model.evaluation_steps);
    result.utility = std::min(result.utility, result.robots[i].utility);
  }
}

} // namespace adea::sim
