#pragma once
// Fixed evaluation workloads for throughput measurements (bench_sim, `adea bench`): the same work
// measured through different paths, so that their ratios mean something.
#include <cstdint>
#include <span>
#include <vector>

#include "sim/controller.hpp"
#include "sim/evaluation.hpp"
#include "sim/model.hpp"

namespace adea::sim {

struct EvaluationTask {
  Genome genome;
  std::uint64_t seed;
};

// A hand-built avoider: turn away from the side that sees something. Survives most start poses.
inline constexpr Genome kAvoiderGenome{1, 1, 1, 1, 1, 1, 1, -1, -1, 1};

// `count` evaluations of kAvoiderGenome that all run their full length (the seeds where it never
// collides), found by evaluating, outside any timing.
std::vector<EvaluationTask> full_length_workload(const Model& model, std::size_t count);

// `count` random genomes (uniform weights, stream `seed`), each with seed = its position: as in
// a GA's first generations, most evaluations end early in a collision.
std::vector<EvaluationTask> random_genome_workload(std::size_t count, std::uint64_t seed);

// The tasks' results through the batched evaluator, in order (sim/batch_evaluation.hpp).
std::vector<EvaluationResult> evaluate_tasks(const Model& model,
                                             std::span<const EvaluationTask> tasks);

} // namespace adea::sim
