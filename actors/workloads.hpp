#pragma once
// Fixed lists of evaluations for throughput measurements (`adea bench`, bench/): the same work
// measured through different paths, so that their ratios mean something.
#include <cstdint>
#include <vector>

#include "adea/config.pb.h"
#include "sim/workloads.hpp"

namespace adea::actors {

using sim::EvaluationTask;

// Every evaluation a real `adea evolve` run makes (seeds 1..runs, `generations` each): the GA's
// mix of early collisions and full-length evaluations.
std::vector<EvaluationTask> ga_mix_workload(const proto::Config& config, std::uint32_t runs,
                                            std::uint32_t generations);

} // namespace adea::actors
