#include "bench/throughput/rounds.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace adea::bench {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

class Rounds {
public:
  Rounds(const std::vector<Case>& cases, const std::vector<unsigned>& thread_counts) {
    for (const auto& c : cases) {
      for (unsigned t : thread_counts) {
        order_.emplace_back(&c, t);
      }
    }
  }

  // One round, forward then backward; its samples are kept. Returns the round's wall seconds.
  double run(std::map<CaseKey, Samples>& kept) {
    double wall = 0.0;
    std::map<CaseKey, Samples> round;
    for (const auto& [c, t] : order_) {
      wall += pass(*c, t, kept, round);
    }
    for (auto it = order_.rbegin(); it != order_.rend(); ++it) {
      wall += pass(*it->first, it->second, kept, round);
    }
    for (auto& [key, sample] : round) {
      auto& k = kept[key];
      k.work = sample.work;
      k.walls.push_back(sample.walls[0] + sample.walls[1]);
    }
    return wall;
  }

private:
  static double pass(const Case& c, unsigned t, const std::map<CaseKey, Samples>& kept,
                     std::map<CaseKey, Samples>& round) {
    const CaseKey key{c.name, t};
    const auto found = kept.find(key);
    const std::uint32_t n = found == kept.end() ? 1 : found->second.runs_per_pass;
    auto& sample = round[key];
    sample.runs_per_pass = n;
    const auto t0 = std::chrono::steady_clock::now();
    for (std::uint32_t k = 0; k < n; ++k) {
      const Work w = c.run(t);
      sample.work.evaluations += w.evaluations;
      sample.work.simulated_steps += w.simulated_steps;
      sample.work.virtual_s += w.virtual_s;
      sample.work.robot_ticks += w.robot_ticks;
    }
    const double dt = seconds_since(t0);
    sample.walls.push_back(dt);
    return dt;
  }

  std::vector<std::pair<const Case*, unsigned>> order_;
};

} // namespace

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double Measurements::ratio(const CaseKey& a, const CaseKey& b) const {
  const auto& sa = samples.at(a);
  const auto& sb = samples.at(b);
  std::vector<double> r;
  for (std::size_t k = 0; k < sa.walls.size(); ++k) {
    r.push_back((amount(sa.work) / sa.walls[k]) / (amount(sb.work) / sb.walls[k]));
  }
  return median(r);
}

Measurements measure(const std::vector<Case>& cases, const std::vector<unsigned>& thread_counts,
                     double budget_s,
                     const std::function<void(unsigned, unsigned, double)>& progress) {
  // A pass of a tenth of a second moved by ±30 % from one round to the next on these shared
  // machines: no pass is shorter than min_sample_s.
  const double min_sample_s = std::clamp(budget_s / 240.0, 0.05, 0.25);
  Rounds rounds(cases, thread_counts);
  // The warm-up round (first touches of memory, the CPU's clock ramping up) sets each pair's
  // runs per pass and the number of rounds the budget allows.
  std::map<CaseKey, Samples> warm_up;
  rounds.run(warm_up);
  Measurements m;
  double round_s = 0.0;
  for (const auto& [key, sample] : warm_up) {
    const double one_run = sample.walls.front() / 2.0;
    const auto runs = static_cast<std::uint32_t>(std::ceil(min_sample_s / std::max(one_run, 1e-6)));
    m.samples[key].runs_per_pass = runs;
    round_s += 2.0 * one_run * runs;
  }
  m.rounds = static_cast<unsigned>(std::clamp(budget_s / std::max(round_s, 1e-6), 3.0, 25.0));
  for (unsigned k = 1; k <= m.rounds; ++k) {
    progress(k, m.rounds, round_s);
    rounds.run(m.samples);
  }
  return m;
}

} // namespace adea::bench
