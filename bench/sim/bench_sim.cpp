// Robot-steps per second of the embedded evaluation on one core, scalar and batched on the same
// work (items_per_second counts robot-steps: clones x steps run), and robot-ticks per second of
// the world's physics.
#include <benchmark/benchmark.h>

#include <vector>

#include "sim/batch_evaluation.hpp"
#include "sim/evaluation.hpp"
#include "sim/ir_medium.hpp"
#include "sim/workloads.hpp"
#include "sim/world_physics.hpp"

namespace {

using adea::sim::EvaluationTask;
using adea::sim::IrMedium;
using adea::sim::WheelSpeeds;
using adea::sim::WorldParams;
using adea::sim::WorldPhysics;

void scalar(benchmark::State& state, const std::vector<EvaluationTask>& tasks) {
  const auto model = adea::sim::default_model();
  std::size_t i = 0;
  std::int64_t robot_steps = 0;
  for (auto _ : state) {
    const auto& t = tasks[i++ % tasks.size()];
    const auto r = adea::sim::evaluate_genome(model, t.genome, t.seed);
    benchmark::DoNotOptimize(r.utility);
    robot_steps += static_cast<std::int64_t>(r.steps_run) * model.clones;
  }
  state.SetItemsProcessed(robot_steps);
}

// kBatchLanes tasks per call. Items are the robot-steps the lanes actually ran: a batch runs
// until its longest lane ends, and the masked-off lanes' time counts for nothing.
void batched(benchmark::State& state, const std::vector<EvaluationTask>& tasks) {
  const auto model = adea::sim::default_model();
  constexpr int kLanes = adea::sim::kBatchLanes;
  std::vector<adea::sim::Genome> genomes(kLanes);
  std::vector<std::uint64_t> seeds(kLanes);
  std::vector<adea::sim::EvaluationResult> results(kLanes);
  std::size_t i = 0;
  std::int64_t robot_steps = 0;
  for (auto _ : state) {
    for (int l = 0; l < kLanes; ++l) {
      const auto& t = tasks[i++ % tasks.size()];
      genomes[l] = t.genome;
      seeds[l] = t.seed;
    }
    adea::sim::evaluate_batch(model, genomes.data(), seeds.data(), kLanes, results.data());
    for (const auto& r : results) {
      benchmark::DoNotOptimize(r.utility);
      robot_steps += static_cast<std::int64_t>(r.steps_run) * model.clones;
    }
  }
  state.SetItemsProcessed(robot_steps);
}

// The whole task list through the lanes at once: a lane that ends takes the next task.
void streamed(benchmark::State& state, const std::vector<EvaluationTask>& tasks) {
  const auto model = adea::sim::default_model();
  std::int64_t robot_steps = 0;
  for (auto _ : state) {
    for (const auto& r : adea::sim::evaluate_tasks(model, tasks)) {
      benchmark::DoNotOptimize(r.utility);
      robot_steps += static_cast<std::int64_t>(r.steps_run) * model.clones;
    }
  }
  state.SetItemsProcessed(robot_steps);
}

const std::vector<EvaluationTask>& full_tasks() {
  static const auto tasks = adea::sim::full_length_workload(adea::sim::default_model(), 32);
  return tasks;
}
const std::vector<EvaluationTask>& random_tasks() {
  static const auto tasks = adea::sim::random_genome_workload(64, 42);
  return tasks;
}

void BM_FullEvaluation(benchmark::State& s) {
  scalar(s, full_tasks());
}
void BM_RandomGenomes(benchmark::State& s) {
  scalar(s, random_tasks());
}
void BM_BatchFullEvaluation(benchmark::State& s) {
  batched(s, full_tasks());
}
void BM_BatchRandomGenomes(benchmark::State& s) {
  batched(s, random_tasks());
}
void BM_StreamRandomGenomes(benchmark::State& s) {
  streamed(s, random_tasks());
}
BENCHMARK(BM_FullEvaluation)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RandomGenomes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BatchFullEvaluation)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BatchRandomGenomes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StreamRandomGenomes)->Unit(benchmark::kMicrosecond);

// ---- The world's physics ----------------------------------------------------------------------
// One tick of the in-process world as the swarm runs it: step() with every robot's wheel speeds,
// sense() of every robot, and the IR medium with each robot putting a gene on the air every third
// tick (the swarm's gene period, 124 ms, over its 40 ms tick). Bodies start where WorldPhysics
// places them (as the swarm's), and drive at fixed speeds of their own, so that they turn, meet
// and slide along the wall. items_per_second counts robot-ticks.

struct WorldBench {
  WorldBench(std::uint32_t robots, float arena_mm)
      : params(params_for(arena_mm)), world(params, robots, 1), medium(params, 1, robots),
        commands(robots) {
    for (std::uint32_t i = 0; i < robots; ++i) {
      // Forward at 300..600 steps/s, turning one way or the other by up to 60 steps/s.
      const int forward = 300 + static_cast<int>((i * 37) % 301);
      const int turn = static_cast<int>((i * 53) % 121) - 60;
      commands[i] = {forward - turn, forward + turn};
    }
  }
  static WorldParams params_for(float arena_mm) {
    adea::proto::WorldConfig c;
    c.set_arena_diameter_mm(arena_mm);
    return adea::sim::make_world_params(c);
  }
  // The IR medium's part of tick `t` (after the step): robot i sends in the ticks t = i mod 3,
  // at a time of its own within the tick (the transceivers are not in step), then what has ended
  // is delivered.
  void ir(std::uint64_t t) {
    const double now = static_cast<double>(t) * params.tick_s;
    for (std::uint32_t i = static_cast<std::uint32_t>(t % 3); i < world.robots(); i += 3) {
      gene.set_index(i % 40);
      gene.set_value(0.25f);
      medium.transmitted(i, now - params.tick_s * (1.0 - (i % 97) / 97.0), gene);
    }
    heard.clear();
    medium.deliver(now, world, heard);
    benchmark::DoNotOptimize(heard.data());
  }
  WorldParams params;
  WorldPhysics world;
  IrMedium medium;
  std::vector<WheelSpeeds> commands;
  adea::proto::GenePacket gene;
  std::vector<adea::sim::IrDelivery> heard;
};

void BM_WorldTick(benchmark::State& state) {
  WorldBench b(static_cast<std::uint32_t>(state.range(0)), static_cast<float>(state.range(1)));
  std::uint64_t t = 0;
  for (auto _ : state) {
    b.world.step(b.commands);
    for (std::uint32_t i = 0; i < b.world.robots(); ++i) {
      const auto raw = b.world.sense(i);
      benchmark::DoNotOptimize(raw);
    }
    b.ir(++t);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * b.world.robots());
}
BENCHMARK(BM_WorldTick)
    ->ArgNames({"robots", "arena_mm"})
    ->Args({128, 2400})
    ->Args({10000, 24000})
    ->Unit(benchmark::kMicrosecond);

} // namespace
