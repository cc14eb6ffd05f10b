// `adea bench`: evaluations per hour, measured honestly in one run. Every case is a fixed amount
// of work; the cases run in interleaved rounds after a warm-up round, figures are medians over
// the rounds and ratios medians of the ratios within a round.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <barrier>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include "adea/reports.pb.h"
#include "apps/adea/commands.hpp"
#include "apps/cli/config_loader.hpp"
#include "apps/cli/json.hpp"
#include "bench/throughput/workloads.hpp"
#include "robot/evolution.hpp"
#include "sim/batch_evaluation.hpp"
#include "sim/evaluation.hpp"
#include "world/swarm.hpp"

namespace adea::app {

namespace {

struct Work {
  std::uint64_t evaluations = 0;
  std::uint64_t simulated_steps = 0; // steps of the 4-clone simulation
  double virtual_s = 0.0;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Tasks per chunk that a thread of the streamed bare loop takes at a time.
constexpr std::size_t kStreamChunk = 64;
// Generations of each GA run (evolve, bare_mix) and of each swarm.
constexpr std::uint32_t kGenerations = 30;

std::uint64_t steps_of(const std::vector<sim::EvaluationResult>& results) {
  std::uint64_t steps = 0;
  for (const auto& r : results) {
    steps += r.steps_run;
  }
  return steps;
}

// `tasks[first, first + count)` through the batched evaluator.
std::uint64_t evaluate_chunk(const sim::Model& model,
                             const std::vector<bench::EvaluationTask>& tasks, std::size_t first,
                             std::size_t count) {
  return steps_of(sim::evaluate_tasks(model, std::span(tasks).subspan(first, count)));
}

// Runs body(0) on the calling thread and body(1..threads-1) on new ones, as the runtime does
// (its event loop's thread is one of its threads), then waits for them all. On these machines
// the same work ran at times 40 % slower on one thread than on another, so that 1-thread
// figures compare best when they come from the same thread.
void on_threads(unsigned threads, const std::function<void(unsigned)>& body) {
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) {
    pool.emplace_back(body, t);
  }
  body(0);
  for (auto& t : pool) {
    t.join();
  }
}

// The bare embedded loop at its fastest, no actors: `threads` plain threads taking chunks of
// kStreamChunk tasks from a shared counter, each chunk streamed through the batch's lanes.
Work bare_stream(const sim::Model& model, const std::vector<bench::EvaluationTask>& tasks,
                 unsigned threads) {
  std::atomic<std::size_t> next{0};
  std::atomic<std::uint64_t> steps{0};
  on_threads(threads, [&](unsigned) {
    std::uint64_t mine = 0;
    for (std::size_t first; (first = next.fetch_add(kStreamChunk)) < tasks.size();) {
      mine += evaluate_chunk(model, tasks, first, std::min(kStreamChunk, tasks.size() - first));
    }
    steps += mine;
  });
  return {tasks.size(), steps.load(), 0.0};
}

// The bare loop doing exactly what adea evolve's simulation pool does, without actors: a GA run's
// generations one after another, each cut into one equal chunk per thread (SimPool's
// jobs_per_generation), the threads meeting at a barrier after every generation.
Work bare_generations(const sim::Model& model,
                      const std::vector<std::vector<bench::EvaluationTask>>& generations,
                      unsigned threads) {
  std::atomic<std::uint64_t> steps{0};
  std::uint64_t evaluations = 0;
  for (const auto& g : generations) {
    evaluations += g.size();
  }
  std::barrier sync(static_cast<std::ptrdiff_t>(threads));
  on_threads(threads, [&](unsigned t) {
    std::uint64_t mine = 0;
    for (const auto& g : generations) {
      const auto chunk = static_cast<std::size_t>(
          sim::chunk_size(static_cast<int>(g.size()), static_cast<int>(threads)));
      const std::size_t first = t * chunk;
      if (first < g.size()) {
        mine += evaluate_chunk(model, g, first, std::min(chunk, g.size() - first));
      }
      sync.arrive_and_wait();
    }
    steps += mine;
  });
  return {evaluations, steps.load(), 0.0};
}

// An 8-robot adea swarm of 30 generations under the virtual clock, recording nothing (or into
// out_dir's results database, as adea swarm --out does).
Work swarm8(const proto::Config& config, std::uint64_t seed, unsigned threads,
            const std::string& out_dir = {}) {
  world::SwarmOptions o;
  o.config = config;
  o.robots = 8;
  o.generations = kGenerations;
  o.seed = seed;
  o.threads = threads;
  o.out_dir = out_dir;
  const auto s = world::run_swarm(o);
  return Work{s.evaluations, s.simulated_steps, s.virtual_time_s};
}

// swarm8 writing its results database as adea swarm does, into a fresh directory under the
// system's temporary directory, removed afterwards.
Work swarm8_db(const proto::Config& config, unsigned threads) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("adea_bench_" + std::to_string(::getpid()));
  struct Removed {
    fs::path dir;
    ~Removed() {
      std::error_code ignored;
      fs::remove_all(dir, ignored);
    }
  } removed{dir};
  fs::remove_all(dir); // a database left by an earlier run would refuse the same generations
  Work w = swarm8(config, 1, threads, dir.string());
  w.virtual_s = 0.0; // the virtual-to-wall figure is swarm8's
  return w;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

int run(const cli::ParsedOptions& options) {
  const double seconds = static_cast<double>(*options.get_int("seconds", 5, 36000));
  const auto config = cli::load_config(options.get("config"), options.all("set"));
  const sim::Model model = sim::make_model(config.sim());
  const unsigned all = std::max(1u, std::thread::hardware_concurrency());
  const std::uint32_t clones = model.clones;

  std::fprintf(stderr, "preparing workloads...\n");
  // 256 distinct full-length evaluations (4 chunks), run 4 times over: long enough that
  // starting the threads is lost in it.
  const auto distinct = sim::full_length_workload(model, 4 * kStreamChunk);
  std::vector<bench::EvaluationTask> full;
  for (int copy = 0; copy < 4; ++copy) {
    full.insert(full.end(), distinct.begin(), distinct.end());
  }
  constexpr std::uint32_t kEvolveRuns = 4;
  const auto generations = bench::ga_mix_generations(config, kEvolveRuns, kGenerations);
  std::vector<bench::EvaluationTask> mix;
  for (const auto& g : generations) {
    mix.insert(mix.end(), g.begin(), g.end());
  }

  struct Case {
    std::string name;
    std::function<Work(unsigned)> run;
  };
  const std::vector<Case> cases{
      {"bare_full", [&](unsigned t) { return bare_stream(model, full, t); }},
      {"bare_mix", [&](unsigned t) { return bare_generations(model, generations, t); }},
      {"bare_mix_stream", [&](unsigned t) { return bare_stream(model, mix, t); }},
      {"evolve",
       [&](unsigned t) {
         Work w;
         for (std::uint32_t run = 1; run <= kEvolveRuns; ++run) {
           robot::EvolutionOptions o;
           o.config = config;
           o.seed = run;
           o.generations = kGenerations;
           o.threads = t;
           for (const auto& g : robot::run_evolution(o).generations) {
             w.evaluations += static_cast<std::uint64_t>(g.outcomes_size());
             w.simulated_steps += g.simulated_steps();
           }
         }
         return w;
       }},
      {"swarm8", [&](unsigned t) { return swarm8(config, 1, t); }},
      {"swarm8_db", [&](unsigned t) { return swarm8_db(config, t); }},
      // What `adea experiment` does with the threads: whole runs side by side, one per thread.
      {"swarm8_runs",
       [&](unsigned t) {
         std::vector<Work> works(t);
         std::vector<std::exception_ptr> errors(t);
         on_threads(t, [&](unsigned k) {
           try {
             works[k] = swarm8(config, k + 1, 1);
           } catch (...) { // kept until every thread is joined
             errors[k] = std::current_exception();
           }
         });
         Work w;
         for (unsigned k = 0; k < t; ++k) {
           if (errors[k]) {
             std::rethrow_exception(errors[k]);
           }
           w.evaluations += works[k].evaluations;
           w.simulated_steps += works[k].simulated_steps;
         }
         return w;
       }},
  };

  // Interleaved rounds: every round runs each case on 1 thread and on all, so that the machine's
  // drift (other tenants, clock changes) falls on all of them alike. Ratios (speed-up,
  // overhead) are medians of the ratios within a round; the figures are medians over rounds.
  std::vector<unsigned> thread_counts{1u};
  if (all > 1) {
    thread_counts.push_back(all);
  }
  struct Samples {
    Work work;
    std::vector<double> walls;
  };
  std::map<std::pair<std::string, unsigned>, Samples> samples;
  // Runs of a case's work per pass, so that no pass is shorter than min_sample_s: a sample of a
  // tenth of a second on these shared machines moved by ±30 % from one round to the next.
  std::map<std::pair<std::string, unsigned>, std::uint32_t> runs;
  const double min_sample_s = std::clamp(seconds / 240.0, 0.05, 0.25);
  // A round runs the (case, threads) list forward, then backward, and adds up the two passes:
  // a drift of the machine's speed during the round then falls alike on every pair compared.
  std::vector<std::pair<const Case*, unsigned>> order;
  for (const auto& c : cases) {
    for (unsigned t : thread_counts) {
      order.emplace_back(&c, t);
    }
  }
  const auto run_round = [&] {
    double round_wall = 0.0;
    std::map<std::pair<std::string, unsigned>, Samples> round;
    const auto run_one = [&](const Case& c, unsigned t) {
      const std::uint32_t n = runs.contains({c.name, t}) ? runs.at({c.name, t}) : 1;
      auto& sample = round[{c.name, t}];
      const auto t0 = std::chrono::steady_clock::now();
      for (std::uint32_t k = 0; k < n; ++k) {
        const Work w = c.run(t);
        sample.work.evaluations += w.evaluations;
        sample.work.simulated_steps += w.simulated_steps;
        sample.work.virtual_s += w.virtual_s;
      }
      const double dt = seconds_since(t0);
      sample.walls.push_back(dt);
      round_wall += dt;
    };
    for (const auto& [c, t] : order) {
      run_one(*c, t);
    }
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
      run_one(*it->first, it->second);
    }
    for (auto& [key, sample] : round) {
      auto& kept = samples[key];
      kept.work = sample.work;
      kept.walls.push_back(sample.walls[0] + sample.walls[1]);
    }
    return round_wall;
  };
  // A warm-up round (first touches of memory, the CPU's clock ramping up), not counted; it sets
  // each case's runs per pass and tells how many rounds the budget allows: at least 3, at most
  // 25.
  run_round();
  double first_round_s = 0.0;
  for (auto& [key, sample] : samples) {
    const double one_run = sample.walls.front() / 2.0;
    runs[key] = static_cast<std::uint32_t>(std::ceil(min_sample_s / std::max(one_run, 1e-6)));
    first_round_s += 2.0 * one_run * runs[key];
  }
  samples.clear();
  const auto rounds =
      static_cast<unsigned>(std::clamp(seconds / std::max(first_round_s, 1e-6), 3.0, 25.0));
  for (unsigned k = 1; k <= rounds; ++k) {
    std::fprintf(stderr, "round %u of %u (%.1f s each)\n", k, rounds, first_round_s);
    run_round();
  }
  const auto ratio_of = [&](const std::pair<std::string, unsigned>& a,
                            const std::pair<std::string, unsigned>& b) {
    // Evaluations per hour of a over b, round by round.
    const auto& sa = samples.at(a);
    const auto& sb = samples.at(b);
    std::vector<double> r;
    for (std::size_t k = 0; k < sa.walls.size(); ++k) {
      r.push_back((static_cast<double>(sa.work.evaluations) / sa.walls[k]) /
                  (static_cast<double>(sb.work.evaluations) / sb.walls[k]));
    }
    return median(r);
  };

  proto::BenchReport report;
  report.set_hardware_threads(all);
  std::printf("%-15s %7s %16s %16s %9s %7s %5s\n", "name", "threads", "evaluations/h",
              "robot-steps/s", "wall_s", "repeats", "runs");
  for (const auto& c : cases) {
    for (unsigned t : thread_counts) {
      const auto& sample = samples.at({c.name, t});
      const double wall = median(sample.walls);
      auto* r = report.add_results();
      r->set_name(c.name);
      r->set_threads(t);
      r->set_evaluations_per_hour(static_cast<double>(sample.work.evaluations) * 3600.0 / wall);
      r->set_robot_steps_per_s(static_cast<double>(sample.work.simulated_steps * clones) / wall);
      r->set_wall_s(wall);
      r->set_repeats(rounds);
      r->set_runs_per_repeat(2 * runs.at({c.name, t})); // the forward and the backward pass
      r->set_evaluations(sample.work.evaluations);
      if (sample.work.virtual_s > 0) {
        r->set_virtual_to_wall(sample.work.virtual_s / wall);
      }
      std::printf("%-15s %7u %16.0f %16.0f %9.3f %7u %5u\n", c.name.c_str(), t,
                  r->evaluations_per_hour(), r->robot_steps_per_s(), r->wall_s(), r->repeats(),
                  r->runs_per_repeat());
    }
    (*report.mutable_speedup())[c.name] = ratio_of({c.name, all}, {c.name, 1u});
  }
  report.set_runtime_overhead(1.0 - ratio_of({"evolve", 1u}, {"bare_mix", 1u}));
  report.set_runtime_overhead_all_threads(1.0 - ratio_of({"evolve", all}, {"bare_mix", all}));
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  report.set_peak_rss_mb(static_cast<double>(usage.ru_maxrss) / 1024.0);

  std::printf("\nspeed-up, %u threads over 1:", all);
  for (const auto& [name, ratio] : report.speedup()) {
    std::printf("  %s %.2fx", name.c_str(), ratio);
  }
  std::printf("\nruntime overhead (evolve vs bare_mix): %.1f %% at 1 thread, %.1f %% at %u\n",
              100.0 * report.runtime_overhead(), 100.0 * report.runtime_overhead_all_threads(),
              all);
  for (const auto& r : report.results()) {
    if (r.name() == "swarm8") {
      std::printf("swarm8 at %u threads: %.0f virtual seconds per wall second\n", r.threads(),
                  r.virtual_to_wall());
    }
  }
  std::printf("peak memory: %.1f MB\n", report.peak_rss_mb());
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
       "are threads, one thread each, as adea experiment runs them (swarm8_runs), each on 1 and "
       "on all hardware threads. The cases run in "
       "interleaved rounds of a fixed amount of work; figures are medians over rounds, ratios "
       "medians of the ratios within a round. Prints a table, the speed-ups, the runtime's "
       "overhead (evolve against bare_mix) and peak memory.",
       {
           {"seconds", "S",
            "rough total time to spend on rounds (a round runs every case on each thread count "
            "in order, then in reverse order, each time repeated back to back to last at least "
            "S/240 s, between 0.05 and 0.25 s; after a warm-up round, at least 3 rounds and at "
            "most 25)",
            "60"},
           {"json", "FILE", "also write the results as JSON to FILE", ""},
           {"config", "FILE", "text-format adea.proto.Config (see proto/adea/config.proto)", ""},
           {"set", "PATH=VALUE", "override one config field", "", true},
       }},
      &run};
  return command;
}

} // namespace adea::app
