#pragma once
// The measurements of `adea bench` as its report (proto/adea/reports.proto, BenchReport): the
// JSON contract researchers' scripts read.
#include <vector>

#include "adea/reports.pb.h"
#include "bench/throughput/cases.hpp"
#include "bench/throughput/rounds.hpp"

namespace adea::bench {

// `all` is the largest thread count measured; `clones` the robots of each embedded simulation.
// The runtime's overhead is left at 0 unless both evolve and bare_mix were measured.
proto::BenchReport make_report(const std::vector<Case>& cases,
                               const std::vector<unsigned>& thread_counts, const Measurements& m,
                               unsigned all, std::uint32_t clones);

} // namespace adea::bench
