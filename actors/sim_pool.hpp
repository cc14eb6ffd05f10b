#pragma once
// The robot's simulation worker pool: evaluates a generation's genomes on the runtime's worker
// threads, one job per fixed chunk of genomes (the batched evaluator, sim/batch_evaluation.hpp),
// and answers at the virtual instant the robot's own CPU would have finished them one after the
// other (simulated steps / sim_rate).
#include <memory>
#include <vector>

#include "adea/evolution.pb.h"
#include "runtime/actor.hpp"
#include "sim/model.hpp"

namespace adea::actors {

struct SimPoolConfig {
  std::shared_ptr<const sim::Model> model;
  float sim_rate_steps_per_s = 150.0f;
  // Answer only once the generation's virtual cost has elapsed on the runtime's clock. Always so
  // under the virtual clock; under the real clock only to pace a desktop like the robot's board.
  bool pace_by_cost = true;
  // Genomes per job, evaluated together by sim::evaluate_batch (results identical to the scalar
  // evaluator). Chunks depend only on the request, so results do not depend on thread count or
  // timing. 1 (default): sim::evaluate_genome, one job per genome. Measured with bench_evolve
  // (30 generations, seeds 1..8): one genome per job ran 2.2 k evaluations/s at 1 thread and
  // 4.1 k at 2; chunks of 8 in the batch ran 0.65-0.8 k and 1.2 k, because a batch runs until its
  // longest lane ends and a GA's early evaluations mostly end at once in a collision.
  int batch_lanes = 1;
};

class SimPool : public runtime::Actor {
public:
  explicit SimPool(SimPoolConfig config);

private:
  void evaluate(proto::EvaluateGeneration&& request, runtime::Context& ctx);
  // One job's outcomes (a chunk of the generation, carried in a GenerationEvaluated).
  void collect(proto::GenerationEvaluated&& chunk, runtime::Context& ctx);

  SimPoolConfig config_;
  runtime::ActorRef requester_;
  proto::GenerationEvaluated answer_;
  std::size_t outstanding_ = 0;
};

} // namespace adea::actors
