// F = V (1 - sqrt(dv)) (1 - p) on hand-computed cases, in both readings.
#include "sim/fitness.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace adea::sim {
namespace {

constexpr auto kProduct = FitnessReading::product_of_averages;
constexpr auto kAverage = FitnessReading::average_of_products;

TEST(Fitness, UtilityOfTerms) {
  EXPECT_FLOAT_EQ(utility_of({1.0f, 0.0f, 0.0f}), 1.0f);
  EXPECT_FLOAT_EQ(utility_of({1.0f, 0.25f, 0.5f}), 0.25f); // 1 * (1 - 0.5) * 0.5
  EXPECT_FLOAT_EQ(utility_of({0.5f, 0.04f, 0.1f}), 0.36f); // 0.5 * 0.8 * 0.9
  EXPECT_FLOAT_EQ(utility_of({1.0f, 1.0f, 0.0f}), 0.0f);
  EXPECT_FLOAT_EQ(utility_of({1.0f, 0.0f, 1.0f}), 0.0f);
  EXPECT_FLOAT_EQ(utility_of({0.0f, 0.0f, 0.0f}), 0.0f);
}

TEST(Fitness, FullSpeedStraightWithNothingSeenScoresOne) {
  FitnessAccumulator acc;
  for (int i = 0; i < 100; ++i) {
    acc.add_step(1.0f, 1.0f, 0.0f);
  }
  const FitnessTerms t = acc.averages(100);
  EXPECT_FLOAT_EQ(t.V, 1.0f);
  EXPECT_EQ(t.dv, 0.0f);
  EXPECT_EQ(t.p, 0.0f);
  EXPECT_FLOAT_EQ(acc.utility(kProduct, 100), 1.0f);
  EXPECT_FLOAT_EQ(acc.utility(kAverage, 100), 1.0f);
}

TEST(Fitness, SpinningInPlaceScoresZero) {
  // left = 1, right = -1: V = 1, dv = |1 - (-1)| / 2 = 1, so 1 - sqrt(dv) = 0.
  FitnessAccumulator acc;
  for (int i = 0; i < 10; ++i) {
    acc.add_step(1.0f, -1.0f, 0.0f);
  }
  const FitnessTerms t = acc.averages(10);
  EXPECT_FLOAT_EQ(t.V, 1.0f);
  EXPECT_FLOAT_EQ(t.dv, 1.0f);
  EXPECT_NEAR(acc.utility(kProduct, 10), 0.0, 1e-6);
  EXPECT_NEAR(acc.utility(kAverage, 10), 0.0, 1e-6);
}

TEST(Fitness, BackwardsCountsAsSpeed) {
  // V is the mean absolute speed; dv the difference of the signed speeds.
  FitnessAccumulator acc;
  acc.add_step(-0.5f, -0.5f, 0.0f);
  EXPECT_FLOAT_EQ(acc.averages(1).V, 0.5f);
  EXPECT_EQ(acc.averages(1).dv, 0.0f);
  EXPECT_FLOAT_EQ(acc.utility(kProduct, 1), 0.5f);
}

TEST(Fitness, ProximityTermIsTheAverageOfTheMostActiveSensor) {
  FitnessAccumulator acc;
  for (const float p : {0.1f, 0.2f, 0.3f, 0.4f}) {
    acc.add_step(1.0f, 1.0f, p);
  }
  EXPECT_FLOAT_EQ(acc.averages(4).p, 0.25f);
  EXPECT_FLOAT_EQ(acc.utility(kProduct, 4), 0.75f);
  EXPECT_FLOAT_EQ(acc.utility(kAverage, 4), 0.75f); // (0.9 + 0.8 + 0.7 + 0.6) / 4
}

TEST(Fitness, TheTwoReadingsDifferOnAMixedCase) {
  // Step 1: straight at full speed, F1 = 1. Step 2: spinning, F2 = 0.
  // Average of products: (1 + 0) / 2 = 0.5.
  // Product of averages: V = 1, dv = 0.5, p = 0 -> 1 - sqrt(0.5) = 0.292893.
  FitnessAccumulator acc;
  acc.add_step(1.0f, 1.0f, 0.0f);
  acc.add_step(1.0f, -1.0f, 0.0f);
  const FitnessTerms t = acc.averages(2);
  EXPECT_FLOAT_EQ(t.V, 1.0f);
  EXPECT_FLOAT_EQ(t.dv, 0.5f);
  EXPECT_EQ(t.p, 0.0f);
  EXPECT_NEAR(acc.utility(kAverage, 2), 0.5, 1e-6);
  EXPECT_NEAR(acc.utility(kProduct, 2), 1.0 - std::sqrt(0.5), 1e-6);
}

TEST(Fitness, TheTwoReadingsOnAMixedCaseWithEveryTerm) {
  // Step 1: left 1, right 0.5, p 0.2: V = 0.75, dv = 0.25, F1 = 0.75 * 0.5 * 0.8 = 0.3.
  // Step 2: left 0.6, right 0.58, p 0.5: V = 0.59, dv = 0.01, F2 = 0.59 * 0.9 * 0.5 = 0.2655.
  // Average of products: 0.28275.
  // Product of averages: V = 0.67, dv = 0.13, p = 0.35: 0.67 (1 - sqrt 0.13) 0.65 = 0.278478.
  FitnessAccumulator acc;
  acc.add_step(1.0f, 0.5f, 0.2f);
  acc.add_step(0.6f, 0.58f, 0.5f);
  const FitnessTerms t = acc.averages(2);
  EXPECT_NEAR(t.V, 0.67, 1e-6);
  EXPECT_NEAR(t.dv, 0.13, 1e-6);
  EXPECT_NEAR(t.p, 0.35, 1e-6);
  EXPECT_NEAR(acc.utility(kAverage, 2), 0.28275, 1e-6);
  EXPECT_NEAR(acc.utility(kProduct, 2), 0.67 * (1.0 - std::sqrt(0.13)) * 0.65, 1e-6);
}

TEST(Fitness, StepsNotRunCountAsStandingStill) {
  // 10 steps straight at full speed out of an evaluation of 40: V = 0.25.
  FitnessAccumulator acc;
  for (int i = 0; i < 10; ++i) {
    acc.add_step(1.0f, 1.0f, 0.2f);
  }
  const FitnessTerms t = acc.averages(40);
  EXPECT_FLOAT_EQ(t.V, 0.25f);
  EXPECT_EQ(t.dv, 0.0f);
  EXPECT_FLOAT_EQ(t.p, 0.05f);
  EXPECT_NEAR(acc.utility(kProduct, 40), 0.25 * 0.95, 1e-6);
  EXPECT_NEAR(acc.utility(kAverage, 40), 10 * 0.8 / 40.0, 1e-6);
  // Far lower than the same behaviour over the steps it ran.
  EXPECT_NEAR(acc.utility(kProduct, 10), 0.8, 1e-6);
}

TEST(Fitness, AnAccumulatorMadeForAReadingGivesThatReading) {
  // The mixed case above: 1 - sqrt(0.5) for the product of averages, 0.5 for the other.
  FitnessAccumulator product(kProduct), average(kAverage);
  for (auto* acc : {&product, &average}) {
    acc->add_step(1.0f, 1.0f, 0.0f);
    acc->add_step(1.0f, -1.0f, 0.0f);
  }
  EXPECT_NEAR(product.utility(kProduct, 2), 1.0 - std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(average.utility(kAverage, 2), 0.5, 1e-6);
  EXPECT_FLOAT_EQ(product.averages(2).dv, 0.5f);
  EXPECT_FLOAT_EQ(average.averages(2).dv, 0.5f);
}

TEST(Fitness, NoStepsScoresZero) {
  const FitnessAccumulator acc;
  EXPECT_EQ(acc.utility(kProduct, 1500), 0.0f);
  EXPECT_EQ(acc.utility(kAverage, 1500), 0.0f);
}

} // namespace
} // namespace adea::sim
