// The batched evaluator against the scalar one, lane by lane and bit for bit: utility, steps
// run, abort cause and robots, and every robot's V, dv, p and F. Genomes and seeds are random;
// the batches mix lanes that end at the first step, lanes that run the full length and lanes in
// between, are filled from 1 to kBatchLanes, and run under both fitness readings and models
// other than the default (2 clones, another aperture, a short table, turns fast enough to need
// advance_pose's cos/sin path).
#include "sim/batch_evaluation.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace adea::sim {
namespace {

std::uint32_t bits(float f) {
  return std::bit_cast<std::uint32_t>(f);
}

// gtest prints floats rounded; the bits tell apart results that differ in the last place.
void expect_identical(const EvaluationResult& scalar, const EvaluationResult& batch,
                      const char* what, std::size_t lane) {
  SCOPED_TRACE(testing::Message() << what << ", lane " << lane);
  EXPECT_EQ(bits(scalar.utility), bits(batch.utility)) << scalar.utility << " " << batch.utility;
  EXPECT_EQ(scalar.steps_run, batch.steps_run);
  EXPECT_EQ(scalar.aborted, batch.aborted);
  EXPECT_EQ(scalar.cause, batch.cause);
  EXPECT_EQ(scalar.robot_a, batch.robot_a);
  EXPECT_EQ(scalar.robot_b, batch.robot_b);
  ASSERT_EQ(scalar.robots.size(), batch.robots.size());
  for (std::size_t i = 0; i < scalar.robots.size(); ++i) {
    const auto& a = scalar.robots[i];
    const auto& b = batch.robots[i];
    EXPECT_EQ(bits(a.terms.V), bits(b.terms.V)) << "robot " << i;
    EXPECT_EQ(bits(a.terms.dv), bits(b.terms.dv)) << "robot " << i;
    EXPECT_EQ(bits(a.terms.p), bits(b.terms.p)) << "robot " << i;
    EXPECT_EQ(bits(a.utility), bits(b.utility)) << "robot " << i;
  }
}

Genome random_genome(Rng& rng) {
  Genome g;
  for (auto& w : g) {
    w = rng.uniform(-1.0f, 1.0f);
  }
  return g;
}

struct Case {
  std::vector<Genome> genomes;
  std::vector<std::uint64_t> seeds;
};

// Compares every lane of batches of each size 1..kBatchLanes cut from `c`.
void expect_batches_match(const Model& model, const Case& c, const char* what) {
  std::vector<EvaluationResult> scalar;
  for (std::size_t i = 0; i < c.genomes.size(); ++i) {
    scalar.push_back(evaluate_genome(model, c.genomes[i], c.seeds[i]));
  }
  std::size_t first = 0;
  for (int count = 1; first < c.genomes.size(); count = count % kBatchLanes + 1) {
    const int n = static_cast<int>(std::min<std::size_t>(count, c.genomes.size() - first));
    std::vector<EvaluationResult> batch(static_cast<std::size_t>(n));
    evaluate_batch(model, c.genomes.data() + first, c.seeds.data() + first, n, batch.data());
    for (int l = 0; l < n; ++l) {
      expect_identical(scalar[first + static_cast<std::size_t>(l)],
                       batch[static_cast<std::size_t>(l)], what,
                       first + static_cast<std::size_t>(l));
    }
    first += static_cast<std::size_t>(n);
  }
  // And the any-size entry point, in full batches.
  const auto all = evaluate_batch(model, c.genomes, c.seeds);
  ASSERT_EQ(all.size(), scalar.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    expect_identical(scalar[i], all[i], what, i);
  }
}

// Random genomes and seeds; every fourth lane is the hand-built avoider of bench_sim, which often
// runs the full length.
Case random_case(std::uint64_t stream, std::size_t count) {
  Rng rng(stream);
  Case c;
  constexpr Genome kAvoider{1, 1, 1, 1, 1, 1, 1, -1, -1, 1};
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint64_t seed = rng.next_u64();
    c.genomes.push_back(i % 4 == 0 ? kAvoider : random_genome(rng));
    c.seeds.push_back(seed);
  }
  return c;
}

// How many of the case's scalar evaluations ended at step 1 and ran the full length.
struct Coverage {
  int first_step = 0;
  int full_length = 0;
  int wall = 0;
  int robot = 0;
};
Coverage coverage(const Model& model, const Case& c) {
  Coverage k;
  for (std::size_t i = 0; i < c.genomes.size(); ++i) {
    const auto r = evaluate_genome(model, c.genomes[i], c.seeds[i]);
    k.first_step += r.steps_run == 1;
    k.full_length += !r.aborted;
    k.wall += r.cause == AbortCause::wall;
    k.robot += r.cause == AbortCause::robot;
  }
  return k;
}

TEST(BatchEvaluation, DefaultModelMatchesScalarLaneByLane) {
  const Model model = default_model();
  const Case c = random_case(1, 200);
  const Coverage k = coverage(model, c);
  EXPECT_GT(k.full_length, 10);
  EXPECT_GT(k.wall, 10);
  EXPECT_GT(k.robot, 5);
  expect_batches_match(model, c, "default model");
}

TEST(BatchEvaluation, AverageOfProductsMatchesScalar) {
  proto::SimConfig config;
  config.set_fitness(proto::FITNESS_AVERAGE_OF_PRODUCTS);
  const Model model = make_model(config);
  expect_batches_match(model, random_case(2, 120), "average of products");
}

// Full-speed starts with no clearance: many evaluations end at the very first step.
TEST(BatchEvaluation, LanesEndingAtTheFirstStepMatchScalar) {
  proto::SimConfig config;
  config.set_start_clearance_mm(0.0f);
  config.set_motor_bias(1.0f);
  config.set_evaluation_steps(300);
  const Model model = make_model(config);
  Case c = random_case(3, 400);
  const Coverage k = coverage(model, c);
  EXPECT_GT(k.first_step, 3);
  expect_batches_match(model, c, "first-step collisions");
}

TEST(BatchEvaluation, TwoClonesOtherApertureMatchScalar) {
  proto::SimConfig config;
  config.set_clones(2);
  config.set_sensor_aperture_deg(100.0f);
  config.set_evaluation_steps(800);
  config.set_fitness(proto::FITNESS_AVERAGE_OF_PRODUCTS);
  const Model model = make_model(config);
  const Case c = random_case(4, 120);
  EXPECT_GT(coverage(model, c).full_length, 5);
  expect_batches_match(model, c, "2 clones, 100 degrees");
}

// Eight small bodies in a larger arena with a three-point table and narrow sensors.
TEST(BatchEvaluation, ManyClonesShortTableMatchScalar) {
  proto::SimConfig config;
  config.set_clones(8);
  config.set_arena_diameter_mm(900.0f);
  config.set_body_radius_mm(25.0f);
  config.set_axle_mm(40.0f);
  config.set_sensor_aperture_deg(20.0f);
  config.set_evaluation_steps(400);
  for (const auto& [d, raw] : {std::pair{2.0f, 3000.0f}, {20.0f, 900.0f}, {45.0f, 50.0f}}) {
    auto* p = config.add_sensor_table();
    p->set_distance_mm(d);
    p->set_raw(raw);
  }
  const Model model = make_model(config);
  expect_batches_match(model, random_case(5, 80), "8 clones, short table");
}

// Wheels fast enough that a step's turn passes 0.25 rad, where advance_pose() leaves its series
// for std::cos and std::sin: those lanes take the scalar path inside the batch.
TEST(BatchEvaluation, LargeTurnsTakeTheScalarPathAndMatch) {
  proto::SimConfig config;
  config.set_max_wheel_speed_mm_s(600.0f);
  config.set_evaluation_steps(300);
  const Model model = make_model(config);
  const float max_phi = 2.0f * model.max_wheel_speed_mm_s / model.axle_mm * model.step_s;
  ASSERT_GT(max_phi, 0.25f);
  expect_batches_match(model, random_case(6, 120), "large turns");
}

// A lane takes the next genome of the queue when its evaluation ends, so which lane runs which
// genome depends on the order of the queue: reversing it must give the reversed results.
TEST(BatchEvaluation, QueueOrderChangesNoResult) {
  const Model model = default_model();
  Case c = random_case(7, 3 * kBatchLanes + 5);
  const auto forward = evaluate_batch(model, c.genomes, c.seeds);
  std::reverse(c.genomes.begin(), c.genomes.end());
  std::reverse(c.seeds.begin(), c.seeds.end());
  const auto backward = evaluate_batch(model, c.genomes, c.seeds);
  ASSERT_EQ(forward.size(), backward.size());
  for (std::size_t i = 0; i < forward.size(); ++i) {
    expect_identical(forward[i], backward[backward.size() - 1 - i], "reversed queue", i);
  }
}

// What the progress callback promises (a SimPool job promises the runtime that much virtual cost
// before it ends): bounds that never shrink, never exceed the steps finally run, and come often
// enough to be of use, here in full batches, a half-filled one, and one genome (scalar path).
TEST(BatchEvaluation, ProgressIsALowerBoundThatOnlyGrows) {
  const Model model = default_model();
  for (const std::size_t count : {std::size_t{1}, std::size_t{5}, 3 * std::size_t{kBatchLanes}}) {
    SCOPED_TRACE(testing::Message() << count << " genomes");
    const Case c = random_case(8, count);
    std::vector<std::uint64_t> reports;
    const auto results =
        evaluate_batch(model, c.genomes, c.seeds, [&](std::uint64_t s) { reports.push_back(s); });
    std::uint64_t total = 0;
    for (const auto& r : results) {
      total += r.steps_run;
    }
    ASSERT_FALSE(reports.empty());
    EXPECT_TRUE(std::is_sorted(reports.begin(), reports.end()));
    EXPECT_LE(reports.back(), total);
    // At least one report per genome (the scalar path, for one genome or a host without AVX,
    // reports as each ends; the lanes every 32 batch steps), and the last one not far short.
    EXPECT_GE(reports.size(), count);
    EXPECT_GE(reports.back(), total / 2);
  }
}

TEST(BatchEvaluation, RejectsBadCounts) {
  const Model model = default_model();
  const Genome g{};
  const std::uint64_t seed = 1;
  EvaluationResult r;
  EXPECT_THROW(evaluate_batch(model, &g, &seed, 0, &r), std::invalid_argument);
  EXPECT_THROW(evaluate_batch(model, &g, &seed, kBatchLanes + 1, &r), std::invalid_argument);
  const std::vector<Genome> genomes(2);
  const std::vector<std::uint64_t> seeds(1);
  EXPECT_THROW(evaluate_batch(model, genomes, seeds), std::invalid_argument);
}

} // namespace
} // namespace adea::sim
