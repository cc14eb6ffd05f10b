#include "actors/sim_pool.hpp"

#include <cmath>

#include "actors/genome_codec.hpp"
#include "runtime/runtime.hpp"
#include "sim/evaluation.hpp"

namespace adea::actors {

SimPool::SimPool(SimPoolConfig config) : config_(std::move(config)) {
  on<proto::EvaluateGeneration>([this](proto::EvaluateGeneration&& m, runtime::Context& ctx) {
    evaluate(std::move(m), ctx);
  });
  on<proto::EvaluationOutcome>(
      [this](proto::EvaluationOutcome&& m, runtime::Context& ctx) { collect(std::move(m), ctx); });
}

void SimPool::evaluate(proto::EvaluateGeneration&& request, runtime::Context& ctx) {
  if (outstanding_ != 0) {
    throw std::logic_error("SimPool: a generation is already being evaluated");
  }
  if (request.genomes_size() != request.seeds_size()) {
    throw std::invalid_argument("EvaluateGeneration: genomes and seeds differ in number");
  }
  requester_ = ctx.sender();
  answer_.Clear();
  answer_.set_generation(request.generation());
  answer_.mutable_outcomes()->Reserve(request.genomes_size());
  for (int i = 0; i < request.genomes_size(); ++i) {
    answer_.add_outcomes();
  }
  outstanding_ = static_cast<std::size_t>(request.genomes_size());
  for (int i = 0; i < request.genomes_size(); ++i) {
    // Each job captures what it reads by value (the model is shared and immutable).
    ctx.submit([model = config_.model, genome = from_msg(request.genomes(i)),
                seed = request.seeds(i), index = static_cast<std::uint32_t>(i)] {
      const auto r = sim::evaluate_genome(*model, genome, seed);
      proto::EvaluationOutcome outcome;
      outcome.set_index(index);
      outcome.set_utility(r.utility);
      outcome.set_steps_run(r.steps_run);
      outcome.set_aborted(r.aborted);
      // The cost is charged once for the whole generation, in collect(): the robot's CPU runs
      // the evaluations one after another, the host runs them side by side.
      return runtime::JobOutput{runtime::box(std::move(outcome)), runtime::Duration::zero()};
    });
  }
  if (outstanding_ == 0) {
    ctx.send(requester_, std::move(answer_));
  }
}

void SimPool::collect(proto::EvaluationOutcome&& outcome, runtime::Context& ctx) {
  const auto index = outcome.index();
  answer_.set_simulated_steps(answer_.simulated_steps() + outcome.steps_run());
  *answer_.mutable_outcomes(static_cast<int>(index)) = std::move(outcome);
  if (--outstanding_ != 0) {
    return;
  }
  const double cost_s =
      static_cast<double>(answer_.simulated_steps()) / config_.sim_rate_steps_per_s;
  answer_.set_cost_s(cost_s);
  if (!config_.pace_by_cost) {
    ctx.send(requester_, std::move(answer_));
    return;
  }
  const auto delay = runtime::Duration(static_cast<std::int64_t>(std::llround(cost_s * 1e9)));
  ctx.after(delay, [this](runtime::Context& c) { c.send(requester_, std::move(answer_)); });
}

} // namespace adea::actors
