#pragma once
// The cases `adea bench` measures: each a fixed amount of work, run on a given number of threads,
// that says how much it did. The same work through different paths (the bare evaluation loop,
// the GA's pipeline, whole swarms), so that their ratios mean something.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "adea/config.pb.h"
#include "bench/throughput/workloads.hpp"
#include "sim/model.hpp"

namespace adea::bench {

// What one run of a case did.
struct Work {
  std::uint64_t evaluations = 0;
  std::uint64_t simulated_steps = 0; // steps of the embedded simulation (all clones together)
  double virtual_s = 0.0;            // virtual time it covered, for the swarm's virtual-to-wall
  std::uint64_t robot_ticks = 0;     // robots x world ticks run (0: no world)
};

// How much a run did, as its ratios compare it: evaluations, or robot-ticks for a case without
// any evaluation (world128).
inline double amount(const Work& w) {
  return static_cast<double>(w.evaluations > 0 ? w.evaluations : w.robot_ticks);
}

struct Case {
  std::string name;
  std::function<Work(unsigned threads)> run;
  bool uses_workloads = false; // reads the prepared Workloads (the bare cases)
};

// The workloads the bare cases share, prepared once, outside any timing.
struct Workloads {
  std::vector<EvaluationTask> full;                     // full-length evaluations
  std::vector<std::vector<EvaluationTask>> generations; // a GA's real mix, generation by generation
  std::vector<EvaluationTask> mix;                      // the same mix as one list
};
Workloads make_workloads(const proto::Config& config, const sim::Model& model);

// Every case, in the order they are run and reported. `config`, `model` and `workloads` must
// outlive them; `workloads` is read only when a case that uses it runs, so that it may be
// prepared after the cases are chosen (and not at all if none of them uses it).
std::vector<Case> make_cases(const proto::Config& config, const sim::Model& model,
                             const Workloads& workloads);

// `all`'s cases named in `names`, in `all`'s order; an empty list: all of them. Throws
// std::invalid_argument naming an unknown name and the known ones.
std::vector<Case> select_cases(std::vector<Case> all, const std::vector<std::string>& names);

// Runs body(0) on the calling thread and body(1..threads-1) on new ones, as the runtime does (its
// event loop's thread is one of its threads), then waits for them all; rethrows the first
// failure once every thread is joined. The same work ran at times much slower on one thread
// than on another of these machines, so 1-thread figures compare best from the same thread.
void on_threads(unsigned threads, const std::function<void(unsigned)>& body);

} // namespace adea::bench
