#pragma once
// The utility of one robot over an evaluation (Floreano and Mondada 1994, as the paper uses it):
//   F = V (1 - sqrt(dv)) (1 - p), every term in [0, 1]
// V: mean absolute wheel speed, dv: absolute difference of the signed wheel speeds (halved, so it
// lies in [0, 1]), p: activation of the most active proximity sensor. Two readings are offered
// (model.fitness): the paper's product of the evaluation's averages (default), or Floreano and
// Mondada's average of the per-step products. Steps not run after an early collision count as
// standing still (V = dv = p = 0), so an early crash scores low.
#include <cmath>
#include <cstdint>

#include "sim/model.hpp"

namespace adea::sim {

struct FitnessTerms {
  float V = 0.0f;
  float dv = 0.0f;
  float p = 0.0f;
};

inline float utility_of(const FitnessTerms& t) {
  return t.V * (1.0f - std::sqrt(t.dv)) * (1.0f - t.p);
}

class FitnessAccumulator {
public:
  FitnessAccumulator() = default;
  // Only the average-of-products reading needs the per-step product (and its square root).
  explicit FitnessAccumulator(FitnessReading reading)
      : per_step_products_(reading == FitnessReading::average_of_products) {}
  // One that has already summed `sums` and `sum_of_products` (the batched evaluator's lanes).
  FitnessAccumulator(FitnessReading reading, FitnessTerms sums, float sum_of_products)
      : sum_(sums), sum_product_(sum_of_products),
        per_step_products_(reading == FitnessReading::average_of_products) {}

  // One control step: wheel commands in [-1, 1], the step's most active sensor in [0, 1].
  void add_step(float left, float right, float max_activation) {
    const FitnessTerms step{0.5f * (std::fabs(left) + std::fabs(right)),
                            0.5f * std::fabs(left - right), max_activation};
    sum_.V += step.V;
    sum_.dv += step.dv;
    sum_.p += step.p;
    if (per_step_products_) {
      sum_product_ += utility_of(step);
    }
  }

  // The averages over `total_steps` (the full evaluation length, not the steps run).
  FitnessTerms averages(std::uint32_t total_steps) const {
    const float k = 1.0f / static_cast<float>(total_steps);
    return {sum_.V * k, sum_.dv * k, sum_.p * k};
  }

  float utility(FitnessReading reading, std::uint32_t total_steps) const {
    if (reading == FitnessReading::average_of_products) {
      return sum_product_ / static_cast<float>(total_steps);
    }
    return utility_of(averages(total_steps));
  }

private:
  FitnessTerms sum_;
  float sum_product_ = 0.0f;
  bool per_step_products_ = true;
};

} // namespace adea::sim
