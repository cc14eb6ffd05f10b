#include "bench/throughput/report.hpp"

#include <sys/resource.h>

namespace adea::bench {

proto::BenchReport make_report(const std::vector<Case>& cases,
                               const std::vector<unsigned>& thread_counts, const Measurements& m,
                               unsigned all, std::uint32_t clones) {
  proto::BenchReport report;
  report.set_hardware_threads(all);
  for (const auto& c : cases) {
    for (unsigned t : thread_counts) {
      const auto& sample = m.samples.at({c.name, t});
      const double wall = median(sample.walls);
      auto* r = report.add_results();
      r->set_name(c.name);
      r->set_threads(t);
      r->set_evaluations_per_hour(static_cast<double>(sample.work.evaluations) * 3600.0 / wall);
      r->set_robot_steps_per_s(static_cast<double>(sample.work.simulated_steps * clones) / wall);
      r->set_robot_ticks_per_s(static_cast<double>(sample.work.robot_ticks) / wall);
      r->set_wall_s(wall);
      r->set_repeats(m.rounds);
      r->set_runs_per_repeat(2 * sample.runs_per_pass); // the forward and the backward pass
      r->set_evaluations(sample.work.evaluations);
      if (sample.work.virtual_s > 0) {
        r->set_virtual_to_wall(sample.work.virtual_s / wall);
      }
    }
    (*report.mutable_speedup())[c.name] = m.ratio({c.name, all}, {c.name, 1u});
  }
  if (m.samples.contains({"evolve", 1u}) && m.samples.contains({"bare_mix", 1u})) {
    report.set_runtime_overhead(1.0 - m.ratio({"evolve", 1u}, {"bare_mix", 1u}));
    report.set_runtime_overhead_all_threads(1.0 - m.ratio({"evolve", all}, {"bare_mix", all}));
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  report.set_peak_rss_mb(static_cast<double>(usage.ru_maxrss) / 1024.0);
  return report;
}

} // namespace adea::bench
