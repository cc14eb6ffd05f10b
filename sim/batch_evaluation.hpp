#pragma once
// The embedded evaluation of several genomes at once, one genome per SIMD lane, in lockstep
// (issue 8, "The batched evaluator"). Each lane gives exactly the EvaluationResult that
// evaluate_genome(model, genome, seed) gives for its genome and seed, bit for bit: the lanes run
// the scalar evaluator's float operations in the same order (no FMA: -ffp-contract=off), draw
// the same random numbers from their own streams, and turn its branches and culling into
// selects of the same values. Lanes whose evaluation has ended (a collision) are masked off;
// the batch stops when none is left.
#include <cstdint>
#include <span>
#include <vector>

#include "sim/evaluation.hpp"

namespace adea::sim {

// The widest batch: 16 float lanes fill one AVX-512 register. Batches of up to 8 run on an
// 8-lane kernel, so that a half-filled batch does not pay for 16 lanes.
inline constexpr int kBatchLanes = 16;

// Evaluates genomes[l] with seeds[l] for l < count, 1 <= count <= kBatchLanes, into out[l].
// out[l] equals evaluate_genome(model, genomes[l], seeds[l]). Throws what evaluate_genome throws
// (place_clones' std::runtime_error) before any lane is run.
void evaluate_batch(const Model& model, const Genome* genomes, const std::uint64_t* seeds,
                    int count, EvaluationResult* out);

// Any number of genomes (genomes.size() == seeds.size()), in batches of kBatchLanes.
std::vector<EvaluationResult> evaluate_batch(const Model& model, std::span<const Genome> genomes,
                                             std::span<const std::uint64_t> seeds);

} // namespace adea::sim
