// Robot-steps per second of the embedded evaluation on one core (issue 2's target: >= 10 M/s).
// items_per_second counts robot-steps: clones x steps actually run.
#include <benchmark/benchmark.h>

#include <vector>

#include "sim/batch_evaluation.hpp"
#include "sim/evaluation.hpp"

namespace {

using adea::sim::Genome;

// A hand-built avoider (turn away from the side that sees something) that survives many full
// evaluations: the "full 1500-step evaluation" case.
constexpr Genome kAvoider{1, 1, 1, 1, 1, 1, 1, -1, -1, 1};

// Seeds whose evaluation of kAvoider runs all its steps, found once, outside the timing.
std::vector<std::uint64_t> full_length_seeds(const adea::sim::Model& model, std::size_t count) {
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t seed = 1; seeds.size() < count; ++seed) {
    if (!adea::sim::evaluate_genome(model, kAvoider, seed).aborted) {
      seeds.push_back(seed);
    }
  }
  return seeds;
}

void BM_FullEvaluation(benchmark::State& state) {
  const auto model = adea::sim::default_model();
  const auto seeds = full_length_seeds(model, 32);
  std::size_t i = 0;
  std::int64_t robot_steps = 0;
  for (auto _ : state) {
    const auto r = adea::sim::evaluate_genome(model, kAvoider, seeds[i++ % seeds.size()]);
    benchmark::DoNotOptimize(r.utility);
    robot_steps += static_cast<std::int64_t>(r.steps_run) * model.clones;
  }
  state.SetItemsProcessed(robot_steps);
}
BENCHMARK(BM_FullEvaluation)->Unit(benchmark::kMicrosecond);

// Random genomes, as in a GA's first generations: most evaluations end early in a collision.
void BM_RandomGenomes(benchmark::State& state) {
  const auto model = adea::sim::default_model();
  adea::sim::Rng rng(42);
  std::vector<Genome> genomes(64);
  for (auto& g : genomes) {
    for (auto& w : g) {
      w = rng.uniform(-1.0f, 1.0f);
    }
  }
  std::size_t i = 0;
  std::int64_t robot_steps = 0;
  for (auto _ : state) {
    const auto r = adea::sim::evaluate_genome(model, genomes[i % genomes.size()], i);
    ++i;
    benchmark::DoNotOptimize(r.utility);
    robot_steps += static_cast<std::int64_t>(r.steps_run) * model.clones;
  }
  state.SetItemsProcessed(robot_steps);
}
BENCHMARK(BM_RandomGenomes)->Unit(benchmark::kMicrosecond);

// The batched evaluator on the same work: kBatchLanes full-length evaluations per batch. Items
// are the robot-steps the lanes actually ran, so the ratio to BM_FullEvaluation is the speed-up.
void BM_BatchFullEvaluation(benchmark::State& state) {
  const auto model = adea::sim::default_model();
  const auto seeds = full_length_seeds(model, 32);
  constexpr int kLanes = adea::sim::kBatchLanes;
  const std::vector<Genome> genomes(kLanes, kAvoider);
  std::vector<std::uint64_t> batch_seeds(kLanes);
  std::vector<adea::sim::EvaluationResult> results(kLanes);
  std::size_t i = 0;
  std::int64_t robot_steps = 0;
  for (auto _ : state) {
    for (auto& s : batch_seeds) {
      s = seeds[i++ % seeds.size()];
    }
    adea::sim::evaluate_batch(model, genomes.data(), batch_seeds.data(), kLanes, results.data());
    for (const auto& r : results) {
      benchmark::DoNotOptimize(r.utility);
      robot_steps += static_cast<std::int64_t>(r.steps_run) * model.clones;
    }
  }
  state.SetItemsProcessed(robot_steps);
}
BENCHMARK(BM_BatchFullEvaluation)->Unit(benchmark::kMicrosecond);

// BM_RandomGenomes' genomes and seeds in batches: lanes end at different steps, and a batch
// runs until its longest lane ends, so masked-off lanes cost time that counts for nothing.
void BM_BatchRandomGenomes(benchmark::State& state) {
  const auto model = adea::sim::default_model();
  adea::sim::Rng rng(42);
  std::vector<Genome> genomes(64);
  for (auto& g : genomes) {
    for (auto& w : g) {
      w = rng.uniform(-1.0f, 1.0f);
    }
  }
  constexpr int kLanes = adea::sim::kBatchLanes;
  std::vector<Genome> batch_genomes(kLanes);
  std::vector<std::uint64_t> batch_seeds(kLanes);
  std::vector<adea::sim::EvaluationResult> results(kLanes);
  std::size_t i = 0;
  std::int64_t robot_steps = 0;
  for (auto _ : state) {
    for (int l = 0; l < kLanes; ++l, ++i) {
      batch_genomes[l] = genomes[i % genomes.size()];
      batch_seeds[l] = i;
    }
    adea::sim::evaluate_batch(model, batch_genomes.data(), batch_seeds.data(), kLanes,
                              results.data());
    for (const auto& r : results) {
      benchmark::DoNotOptimize(r.utility);
      robot_steps += static_cast<std::int64_t>(r.steps_run) * model.clones;
    }
  }
  state.SetItemsProcessed(robot_steps);
}
BENCHMARK(BM_BatchRandomGenomes)->Unit(benchmark::kMicrosecond);

} // namespace
