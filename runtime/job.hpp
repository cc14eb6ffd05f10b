#pragma once
// Virtual-cost jobs: a pure computation the host runs on any worker thread, whose result reaches
// the submitting actor as a message at virtual instant (submit time + cost).
#include "runtime/message.hpp"
#include "runtime/time.hpp"

#include <functional>

namespace adea::runtime {

struct JobOutput {
  MessagePtr result;
  // The virtual time the computation took (e.g. steps run / sim_rate). May only be known at the
  // end: an evaluation aborted at a collision costs less.
  Duration cost{0};
};

// What a running job may tell the virtual clock as it goes: that its cost will be at least
// `cost`. The clock may then advance to submit + cost while the job still runs, so a job whose
// cost is known only at the end (min_cost 0) need not hold everyone else back until it ends. A
// job whose final cost is below what it promised fails (supervision), under either clock; the
// real clock has no use for the promise otherwise. Call it only from the job's own thread.
class JobProgress {
public:
  virtual void at_least(Duration cost) = 0;

protected:
  ~JobProgress() = default;
};

struct Job {
  // Runs on a worker thread, concurrently with the actors and other jobs: capture by value and
  // touch no actor state.
  std::function<JobOutput(JobProgress&)> work;
  // A promise that cost >= min_cost (lookahead): the virtual clock may advance to
  // submit + min_cost while the job still runs. A job that breaks it fails (supervision).
  Duration min_cost{0};
};

} // namespace adea::runtime
