#include "bench/throughput/cases.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <barrier>
#include <exception>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <thread>

#include "robot/evolution.hpp"
#include "sim/batch_evaluation.hpp"
#include "world/swarm.hpp"
#include "world/world_run.hpp"

namespace adea::bench {

namespace {

// Tasks per chunk that a thread of the streamed bare loop takes at a time.
constexpr std::size_t kStreamChunk = 64;
// Generations of each GA run (evolve, bare_mix) and of each swarm.
constexpr std::uint32_t kGenerations = 30;
// GA runs (seeds 1..kEvolveRuns) in the evolve and bare_mix cases.
constexpr std::uint32_t kEvolveRuns = 4;
// The large swarm (world128, swarm128): its robots in an arena of this diameter, and the world
// ticks of world128 (100 virtual seconds at the default 40 ms tick) and generations of swarm128.
constexpr std::uint32_t kLargeRobots = 128;
constexpr float kLargeArenaMm = 2400.0f;
constexpr std::uint64_t kWorldTicks = 2500;
constexpr std::uint32_t kLargeGenerations = 10;

std::uint64_t steps_of(const std::vector<sim::EvaluationResult>& results) {
  std::uint64_t steps = 0;
  for (const auto& r : results) {
    steps += r.steps_run;
  }
  return steps;
}

// `tasks[first, first + count)` through the batched evaluator.
std::uint64_t evaluate_chunk(const sim::Model& model, const std::vector<EvaluationTask>& tasks,
                             std::size_t first, std::size_t count) {
  return steps_of(sim::evaluate_tasks(model, std::span(tasks).subspan(first, count)));
}

// The bare embedded loop at its fastest, no actors: `threads` plain threads taking chunks of
// kStreamChunk tasks from a shared counter, each chunk streamed through the batch's lanes.
Work bare_stream(const sim::Model& model, const std::vector<EvaluationTask>& tasks,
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
  return {tasks.size(), steps.load(), 0.0, 0};
}

// The bare loop doing exactly what adea evolve's simulation pool does, without actors: a GA run's
// generations one after another, each cut into one equal chunk per thread (SimPool's
// jobs_per_generation), the threads meeting at a barrier after every generation.
Work bare_generations(const sim::Model& model,
                      const std::vector<std::vector<EvaluationTask>>& generations,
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
      try {
        if (first < g.size()) {
          mine += evaluate_chunk(model, g, first, std::min(chunk, g.size() - first));
        }
      } catch (...) {
        sync.arrive_and_drop(); // the others must not wait for this thread at the barrier
        throw;
      }
      sync.arrive_and_wait();
    }
    steps += mine;
  });
  return {evaluations, steps.load(), 0.0, 0};
}

// adea evolve's pipeline: kEvolveRuns GA runs, one after another.
Work evolve(const proto::Config& config, unsigned threads) {
  Work w;
  for (std::uint32_t run = 1; run <= kEvolveRuns; ++run) {
    robot::EvolutionOptions o;
    o.config = config;
    o.seed = run;
    o.generations = kGenerations;
    o.threads = threads;
    for (const auto& g : robot::run_evolution(o).generations) {
      w.evaluations += static_cast<std::uint64_t>(g.outcomes_size());
      w.simulated_steps += g.simulated_steps();
    }
  }
  return w;
}

// An adea swarm under the virtual clock, recording nothing (or into out_dir's results database,
// as adea swarm --out does).
Work swarm(const proto::Config& config, std::uint32_t robots, std::uint32_t generations,
           std::uint64_t seed, unsigned threads, const std::string& out_dir = {}) {
  world::SwarmOptions o;
  o.config = config;
  o.robots = robots;
  o.generations = generations;
  o.seed = seed;
  o.threads = threads;
  o.out_dir = out_dir;
  const auto s = world::run_swarm(o);
  return Work{s.evaluations, s.simulated_steps, s.virtual_time_s, robots * s.world_ticks};
}

// The 8-robot swarm of 30 generations.
Work swarm8(const proto::Config& config, std::uint64_t seed, unsigned threads,
            const std::string& out_dir = {}) {
  return swarm(config, 8, kGenerations, seed, threads, out_dir);
}

// `run` given a fresh directory under the system's temporary directory, removed afterwards.
Work in_temporary_dir(const std::function<Work(const std::string& dir)>& run) {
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
  return run(dir.string());
}

// swarm8 writing its results database as adea swarm does.
Work swarm8_db(const proto::Config& config, unsigned threads) {
  Work w =
      in_temporary_dir([&](const std::string& dir) { return swarm8(config, 1, threads, dir); });
  w.virtual_s = 0.0; // the virtual-to-wall figure is swarm8's
  return w;
}

// The large swarm's configuration: `config` in the larger arena.
proto::Config large_arena(proto::Config config) {
  config.mutable_world()->set_arena_diameter_mm(kLargeArenaMm);
  return config;
}

// adea swarm --robots 128 --generations 10 --seed 1 --set world.arena_diameter_mm=2400, writing
// its results database.
Work swarm128(const proto::Config& config, unsigned threads) {
  return in_temporary_dir([&](const std::string& dir) {
    return swarm(config, kLargeRobots, kLargeGenerations, 1, threads, dir);
  });
}

// The reality side of swarm128 alone: the world, its record (a pose every tick), and 128 robots'
// SPI drivers and IR transceivers, every robot driving the same fixed controller; no GA.
Work world128(const proto::Config& config, unsigned threads) {
  world::FixedControllersOptions o;
  o.config = config;
  o.config.mutable_world()->set_poses_every(1);
  o.robots = kLargeRobots;
  o.ticks = kWorldTicks;
  o.seed = 1;
  o.threads = threads;
  const auto r = world::run_fixed_controllers(o);
  return Work{0, 0, 0.0, r.robot_ticks};
}

// What `adea experiment` does with the threads: whole swarms side by side, one per thread.
Work swarm8_runs(const proto::Config& config, unsigned threads) {
  std::vector<Work> works(threads);
  on_threads(threads, [&](unsigned k) { works[k] = swarm8(config, k + 1, 1); });
  Work w;
  for (const auto& one : works) {
    w.evaluations += one.evaluations;
    w.simulated_steps += one.simulated_steps;
    w.robot_ticks += one.robot_ticks;
  }
  return w;
}

} // namespace

void on_threads(unsigned threads, const std::function<void(unsigned)>& body) {
  std::vector<std::exception_ptr> errors(threads);
  const auto guarded = [&](unsigned t) {
    try {
      body(t);
    } catch (...) { // kept until every thread is joined
      errors[t] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) {
    pool.emplace_back(guarded, t);
  }
  guarded(0);
  for (auto& t : pool) {
    t.join();
  }
  for (const auto& e : errors) {
    if (e) {
      std::rethrow_exception(e);
    }
  }
}

Workloads make_workloads(const proto::Config& config, const sim::Model& model) {
  Workloads w;
  // 256 distinct full-length evaluations (4 chunks), run 4 times over: long enough that starting
  // the threads is lost in it.
  const auto distinct = sim::full_length_workload(model, 4 * kStreamChunk);
  for (int copy = 0; copy < 4; ++copy) {
    w.full.insert(w.full.end(), distinct.begin(), distinct.end());
  }
  w.generations = ga_mix_generations(config, kEvolveRuns, kGenerations);
  for (const auto& g : w.generations) {
    w.mix.insert(w.mix.end(), g.begin(), g.end());
  }
  return w;
}

std::vector<Case> make_cases(const proto::Config& config, const sim::Model& model,
                             const Workloads& workloads) {
  const auto& w = workloads;
  // The large swarm's configuration, made once and kept by its cases.
  auto large = std::make_shared<const proto::Config>(large_arena(config));
  return {
      {"bare_full", [&](unsigned t) { return bare_stream(model, w.full, t); }, true},
      {"bare_mix", [&](unsigned t) { return bare_generations(model, w.generations, t); }, true},
      {"bare_mix_stream", [&](unsigned t) { return bare_stream(model, w.mix, t); }, true},
      {"evolve", [&](unsigned t) { return evolve(config, t); }},
      {"swarm8", [&](unsigned t) { return swarm8(config, 1, t); }},
      {"swarm8_db", [&](unsigned t) { return swarm8_db(config, t); }},
      {"swarm8_runs", [&](unsigned t) { return swarm8_runs(config, t); }},
      {"world128", [large](unsigned t) { return world128(*large, t); }},
      {"swarm128", [large](unsigned t) { return swarm128(*large, t); }},
  };
}

std::vector<Case> select_cases(std::vector<Case> all, const std::vector<std::string>& names) {
  if (names.empty()) {
    return all;
  }
  std::string known;
  for (const auto& c : all) {
    known += (known.empty() ? "" : ", ") + c.name;
  }
  for (const auto& n : names) {
    if (std::none_of(all.begin(), all.end(), [&](const Case& c) { return c.name == n; })) {
      throw std::invalid_argument("unknown case '" + n + "' (the cases: " + known + ")");
    }
  }
  std::erase_if(all, [&](const Case& c) {
    return std::find(names.begin(), names.end(), c.name) == names.end();
  });
  return all;
}

} // namespace adea::bench
