// `adea bench`: evaluations per hour, measured honestly in one run. The cases and the rounds that
// measure them are bench/throughput's; this file reads the options and prints.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "adea/reports.pb.h"
#include "apps/adea/commands.hpp"
#include "apps/cli/config_loader.hpp"
#include "apps/cli/json.hpp"
#include "bench/throughput/cases.hpp"
#include "bench/throughput/report.hpp"
#include "bench/throughput/rounds.hpp"
#include "sim/effective_config.hpp"
#include "sim/model.hpp"

namespace adea::app {

namespace {

void print_table(const proto::BenchReport& report) {
  std::printf("%-15s %7s %16s %16s %14s %9s %7s %5s\n", "name", "threads", "evaluations/h",
              "robot-steps/s", "robot-ticks/s", "wall_s", "repeats", "runs");
  for (const auto& r : report.results()) {
    std::printf("%-15s %7u %16.0f %16.0f %14.0f %9.3f %7u %5u\n", r.name().c_str(), r.threads(),
                r.evaluations_per_hour(), r.robot_steps_per_s(), r.robot_ticks_per_s(), r.wall_s(),
                r.repeats(), r.runs_per_repeat());
  }
}

void print_summary(const proto::BenchReport& report, unsigned all) {
  std::printf("\nspeed-up, %u threads over 1:", all);
  for (const auto& [name, ratio] : report.speedup()) {
    std::printf("  %s %.2fx", name.c_str(), ratio);
  }
  std::printf("\n");
  if (report.speedup().contains("evolve") && report.speedup().contains("bare_mix")) {
    std::printf("runtime overhead (evolve vs bare_mix): %.1f %% at 1 thread, %.1f %% at %u\n",
                100.0 * report.runtime_overhead(), 100.0 * report.runtime_overhead_all_threads(),
                all);
  }
  for (const auto& r : report.results()) {
    if (r.name() == "swarm8" || r.name() == "swarm128") {
      std::printf("%s at %u threads: %.0f virtual seconds per wall second\n", r.name().c_str(),
                  r.threads(), r.virtual_to_wall());
    }
  }
  std::printf("peak memory: %.1f MB\n", report.peak_rss_mb());
}

int run(const cli::ParsedOptions& options) {
  const double seconds = static_cast<double>(*options.get_int("seconds", 5, 36000));
  const auto given = cli::load_config(options.get("config"), options.all("set"));
  cli::warn_reality_gaps("adea bench", given);
  const auto config = sim::effective_config(given);
  const sim::Model model = sim::make_model(config.sim());
  const unsigned all = std::max(1u, std::thread::hardware_concurrency());

  bench::Workloads workloads; // prepared below if a case chosen uses it
  std::vector<bench::Case> cases;
  try {
    const auto names = options.get("cases");
    cases = bench::select_cases(bench::make_cases(config, model, workloads),
                                names ? cli::split_commas(*names) : std::vector<std::string>{});
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(std::string("--cases: ") + e.what());
  }
  if (std::any_of(cases.begin(), cases.end(), [](const auto& c) { return c.uses_workloads; })) {
    std::fprintf(stderr, "preparing workloads...\n");
    workloads = bench::make_workloads(config, model);
  }
  std::vector<unsigned> thread_counts{1u};
  if (all > 1) {
    thread_counts.push_back(all);
  }
  const auto measured =
      bench::measure(cases, thread_counts, seconds, [](unsigned k, unsigned n, double round_s) {
        std::fprintf(stderr, "round %u of %u (%.1f s each)\n", k, n, round_s);
      });
  const auto report = bench::make_report(cases, thread_counts, measured, all, model.clones);
  print_table(report);
  print_summary(report, all);
  if (const auto path = options.get("json")) {
    std::ofstream out(*path);
    out << cli::to_json(report) << "\n";
    if (!out) {
      throw std::runtime_error("--json: cannot write '" + *path + "'");
    }
  }
  return 0;
}

} // namespace

const Command& bench_command() {
  static const Command command{
      {"bench",
       "Measure throughput in evaluations per hour: the bare embedded evaluation loop (no "
       "actors, the batched evaluator; bare_full: full-length evaluations; bare_mix: a GA run's "
       "real mix, generation by generation in the simulation pool's batches; bare_mix_stream: "
       "the same mix streamed through the lanes), adea evolve's pipeline, an 8-robot adea "
       "swarm under the virtual clock (swarm8; swarm8_db: writing its results database, as adea "
       "swarm does), and as many such swarms side by side as there "
       "are threads, one thread each, as adea experiment runs them (swarm8_runs); then 128 "
       "robots in a 2400 mm arena (world.arena_diameter_mm set to 2400 over the configuration "
       "given): the reality side alone (world128: the world, its record with a pose every tick, "
       "and the robots' SPI drivers and IR transceivers, every robot driving the same fixed "
       "controller for 2500 world ticks, no GA) and the whole swarm (swarm128: adea swarm "
       "--robots 128 --generations 10 --seed 1, writing its results database); each on 1 and "
       "on all hardware threads. The cases run in "
       "interleaved rounds of a fixed amount of work; figures are medians over rounds, ratios "
       "medians of the ratios within a round (of evaluations per hour, or of robot-ticks per "
       "second for world128). Prints a table, the speed-ups, the runtime's overhead (evolve "
       "against bare_mix) and peak memory. robot-ticks/s (robot_ticks_per_s in the JSON): "
       "robots x world ticks run, per wall second; 0 for a case with no world.",
       cli::join(
           {{{"seconds", "S",
              "rough total time to spend on rounds (a round runs every case on each thread count "
              "in order, then in reverse order, each time repeated back to back to last at least "
              "S/240 s, between 0.05 and 0.25 s; after a warm-up round, at least 3 rounds and at "
              "most 25)",
              "60"},
             {"cases", "NAME[,NAME...]",
              "measure only these cases (bare_full, bare_mix, bare_mix_stream, evolve, swarm8, "
              "swarm8_db, swarm8_runs, world128, swarm128), in that order whatever the order "
              "given; the runtime's overhead is reported (else 0 in the JSON) only with evolve "
              "and bare_mix",
              ""},
             {"json", "FILE", "also write the results as JSON to FILE", ""}},
            cli::config_options("sim.evaluation_steps=500")})},
      &run};
  return command;
}

} // namespace adea::app
