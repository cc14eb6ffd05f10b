#pragma once
// Fixed lists of evaluations for throughput measurements (`adea bench`, bench/): the same work
// measured through different paths, so that their ratios mean something.
#include <cstdint>
#include <vector>

#include "adea/config.pb.h"
#include "sim/controller.hpp"
#include "sim/model.hpp"

namespace adea::actors {

struct EvaluationTask {
  sim::Genome genome;
  std::uint64_t seed;
};

// Every evaluation a real `adea evolve` run makes (seeds 1..runs, `generations` each): the GA's
// mix of early collisions and full-length evaluations.
std::vector<EvaluationTask> ga_mix_workload(const proto::Config& config, std::uint32_t runs,
                                            std::uint32_t generations);

// `count` evaluations that all run their full length: a hand-built avoider at the start poses
// (seeds) where it never collides.
std::vector<EvaluationTask> full_length_workload(const sim::Model& model, std::size_t count);

} // namespace adea::actors
