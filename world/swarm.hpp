#pragma once
// The virtual swarm (`adea swarm`): N robots, each an actor group (GA, SimPool, SPI driver, IR
// transceiver) bound through hal's virtual backends to one World actor, plus the recorder, in one
// runtime. Under the virtual clock each robot's generation costs its simulated steps / sim_rate
// virtual seconds while the world ticks on, and the run is a pure function of (config, seed).
#include <functional>
#include <string>

#include "adea/config.pb.h"
#include "adea/evolution.pb.h"
#include "runtime/runtime.hpp"
#include "world/world_tick.hpp"

namespace adea::world {

struct SwarmOptions {
  proto::Config config;
  std::uint32_t robots = 4;
  std::uint32_t generations = 30;
  std::uint64_t seed = 1;
  unsigned threads = 0;
  // Each robot's SimPoolConfig. No evaluation depends on it, but the order of events falling on
  // the same nanosecond can (sim_pool.hpp): keep it the same at every --threads.
  int jobs_per_generation = 1;
  runtime::ClockKind clock = runtime::ClockKind::virtual_time;
  // Under the real clock: clock seconds per wall second (adea world's --speed). Every robot's
  // generation is paced at its steps / ga.sim_rate_steps_per_s of clock time, as under the
  // virtual clock, so a real-clock run takes the virtual run's time, divided by this.
  double speed = 1.0;
  std::string out_dir;   // empty: record nothing (no folder is claimed)
  std::uint32_t run = 0; // the `run` key of every row
  std::function<void(const proto::GenerationReport&)> on_generation;
  TickObserver on_tick; // the world's onlooker (world_tick.hpp); empty: none
  // Under the virtual clock the world runs every robot's SPI exchange and IR poll inside its own
  // tick, one event for all (hal::VirtualPort's world_drives). True: each driver keeps its own
  // timers there too, as under the real clock and on a robot: slower, the same rows (tested).
  bool drivers_on_timers = false;
};

// The last generation's utilities over the robots that reported it: the swarm's fitness.
struct LastGeneration {
  std::uint32_t robots = 0;     // that reported it
  float best = 0.0f;            // the highest best utility of any robot
  std::uint32_t best_robot = 0; // whose it is (the lowest id among equals)
  double mean_best = 0.0;       // the robots' best utilities, averaged
  double mean = 0.0;            // the robots' mean utilities, averaged
  void add(const proto::GenerationReport& r) {
    if (robots == 0 || r.best_utility() > best ||
        (r.best_utility() == best && r.robot() < best_robot)) {
      best = r.best_utility();
      best_robot = r.robot();
    }
    ++robots;
    mean_best += (r.best_utility() - mean_best) / robots;
    mean += (r.mean_utility() - mean) / robots;
  }
};

struct SwarmSummary {
  std::uint64_t generations = 0; // reported, over all robots
  std::uint64_t evaluations = 0;
  std::uint64_t simulated_steps = 0;
  double virtual_time_s = 0.0;   // the run's end on its clock
  std::uint64_t world_ticks = 0; // the world's ticks run
  std::uint64_t genes_delivered = 0, genes_lost = 0, genes_unheard = 0;
  // Resumed: the robot-generations out_dir already held (replayed, not written again).
  std::uint64_t resumed_generations = 0;
  bool already_complete = false; // out_dir held this whole run: nothing was run, nothing written
  LastGeneration last;           // of the run's last generation (generations - 1)
};

// Throws sim::ConfigError for a bad configuration, results::FolderRefused for an out_dir that
// cannot be used (nothing in it changed), std::runtime_error for failures while running (a
// resumed run that computes other rows than the database's among them).
SwarmSummary run_swarm(const SwarmOptions& options);

} // namespace adea::world
