#include "sim/workloads.hpp"

#include <stdexcept>

#include "sim/batch_evaluation.hpp"
#include "sim/evaluation.hpp"
#include "sim/rng.hpp"

namespace adea::sim {

std::vector<EvaluationTask> full_length_workload(const Model& model, std::size_t count) {
  std::vector<EvaluationTask> tasks;
  const std::uint64_t give_up = 100 * count + 1000;
  for (std::uint64_t seed = 1; tasks.size() < count; ++seed) {
    if (seed > give_up) {
      throw std::runtime_error("full_length_workload: the avoider collides under this model");
    }
    if (!evaluate_genome(model, kAvoiderGenome, seed).aborted) {
      tasks.push_back({kAvoiderGenome, seed});
    }
  }
  return tasks;
}

std::vector<EvaluationTask> random_genome_workload(std::size_t count, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<EvaluationTask> tasks(count);
  for (std::size_t i = 0; i < count; ++i) {
    for (auto& w : tasks[i].genome) {
      w = rng.uniform(-1.0f, 1.0f);
    }
    tasks[i].seed = i;
  }
  return tasks;
}

std::vector<EvaluationResult> evaluate_tasks(const Model& model,
                                             std::span<const EvaluationTask> tasks) {
  std::vector<Genome> genomes;
  std::vector<std::uint64_t> seeds;
  for (const auto& t : tasks) {
    genomes.push_back(t.genome);
    seeds.push_back(t.seed);
  }
  return evaluate_batch(model, genomes, seeds);
}

} // namespace adea::sim
