#pragma once
// Measuring the cases on machines whose speed drifts: interleaved rounds. Every round runs each
// (case, threads) pair forward through the list, then backward, adding up the two passes, so that
// a drift of the machine's speed during a round falls alike on every pair compared. Each pass
// repeats a case's work back to back until it has lasted at least min_sample_s. A warm-up round,
// not counted, sets those repeats and how many rounds the budget allows (at least 3, at most 25).
// Figures are medians over the rounds; ratios are medians of the ratios within a round.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "bench/throughput/cases.hpp"

namespace adea::bench {

using CaseKey = std::pair<std::string, unsigned>; // (case name, threads)

struct Samples {
  Work work;                 // what one round's two passes did together
  std::vector<double> walls; // wall seconds of each counted round's two passes
  std::uint32_t runs_per_pass = 1;
};

struct Measurements {
  std::map<CaseKey, Samples> samples;
  unsigned rounds = 0;
  // Median over rounds of a's rate over b's: evaluations per hour, or robot-ticks per second for
  // cases without evaluations (amount()).
  double ratio(const CaseKey& a, const CaseKey& b) const;
};

// Runs `cases` on every count of `thread_counts` for about `budget_s` seconds. `progress` is
// told each counted round as it starts (k of n, the warm-up round's length).
Measurements measure(const std::vector<Case>& cases, const std::vector<unsigned>& thread_counts,
                     double budget_s,
                     const std::function<void(unsigned k, unsigned n, double round_s)>& progress);

double median(std::vector<double> v);

} // namespace adea::bench
