// The paper's network (II-C): outputs computed by hand from the genome and the activations.
#include "sim/controller.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/config_error.hpp"

namespace adea::sim {
namespace {

using ::testing::HasSubstr;

TEST(Controller, HandComputedOutputs) {
  const Genome w{0.5f, -0.25f, 1.0f, 0.75f, 0.1f, -1.0f, 0.5f, -0.5f, 1.0f, 0.25f};
  const float x[6] = {0.2f, 0.4f, 0.1f, 0.3f, 0.5f, 0.2f};
  // h1 = 0.5*0.2 - 0.25*0.4 + 1*0.1 = 0.1; h2 = 0.75*0.3 + 0.1*0.5 - 1*0.2 = 0.075
  // left = 0.5*0.1 - 0.5*0.075 + 0.3 = 0.3125; right = 1*0.1 + 0.25*0.075 + 0.3 = 0.41875
  const WheelCommand c = run_controller(w, x, 0.3f);
  EXPECT_NEAR(c.left, 0.3125, 1e-6);
  EXPECT_NEAR(c.right, 0.41875, 1e-6);
}

TEST(Controller, LeftSensorsFeedH1AndRightSensorsFeedH2) {
  // Only w6 (h1 -> left) and w9 (h2 -> right) connect: left = h1, right = h2.
  for (int j = 0; j < 6; ++j) {
    SCOPED_TRACE(j);
    Genome w{};
    w[j] = 0.5f; // one input weight
    w[6] = 1.0f;
    w[9] = 1.0f;
    float x[6] = {0, 0, 0, 0, 0, 0};
    x[j] = 0.8f;
    const WheelCommand c = run_controller(w, x, 0.0f);
    if (j < 3) { // x1..x3 into h1
      EXPECT_FLOAT_EQ(c.left, 0.4f);
      EXPECT_EQ(c.right, 0.0f);
    } else { // x4..x6 into h2
      EXPECT_EQ(c.left, 0.0f);
      EXPECT_FLOAT_EQ(c.right, 0.4f);
    }
  }
  // The cross weights: w7 (h2 -> left) and w8 (h1 -> right).
  const Genome w{1, 0, 0, 1, 0, 0, 0, -0.5f, 0.25f, 0};
  const float x[6] = {0.4f, 0, 0, 0.6f, 0, 0};
  const WheelCommand c = run_controller(w, x, 0.1f);
  EXPECT_NEAR(c.left, -0.5 * 0.6 + 0.1, 1e-6);
  EXPECT_NEAR(c.right, 0.25 * 0.4 + 0.1, 1e-6);
}

TEST(Controller, ClampsAtFullSpeed) {
  const Genome w{1, 1, 1, 1, 1, 1, 1, 1, -1, -1};
  const float x[6] = {1, 1, 1, 1, 1, 1};
  // h1 = h2 = 3: left = 6 + 0.3 -> 1, right = -6 + 0.3 -> -1.
  const WheelCommand c = run_controller(w, x, 0.3f);
  EXPECT_EQ(c.left, 1.0f);
  EXPECT_EQ(c.right, -1.0f);
  // Just inside the limits nothing is clamped: h1 = 0.7, left = 0.7 + 0.3 = 1, right = -0.7 + 0.3.
  const Genome v{1, 0, 0, 0, 0, 0, 1, 0, -1, 0};
  const float y[6] = {0.7f, 0, 0, 0, 0, 0};
  const WheelCommand d = run_controller(v, y, 0.3f);
  EXPECT_NEAR(d.left, 1.0, 1e-6);
  EXPECT_NEAR(d.right, -0.4, 1e-6);
  EXPECT_EQ(clamp_unit(1.0001f), 1.0f);
  EXPECT_EQ(clamp_unit(-7.0f), -1.0f);
  EXPECT_EQ(clamp_unit(0.25f), 0.25f);
}

TEST(Controller, OnlyTheBiasWhenNothingIsSensed) {
  const Genome w{1, -1, 0.5f, -0.5f, 0.25f, 1, -1, 1, 0.75f, -0.75f};
  const float x[6] = {0, 0, 0, 0, 0, 0};
  const WheelCommand c = run_controller(w, x, 0.3f);
  EXPECT_EQ(c.left, 0.3f);
  EXPECT_EQ(c.right, 0.3f);
  const WheelCommand d = run_controller(w, x, 0.0f);
  EXPECT_EQ(d.left, 0.0f);
  EXPECT_EQ(d.right, 0.0f);
}

void expect_genome_rejected(const Genome& g, const std::string& weight) {
  try {
    check_genome(g);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "genome");
    EXPECT_THAT(e.what(), HasSubstr(weight));
  }
}

TEST(Controller, CheckGenomeRejectsOutOfRangeAndNonFiniteWeights) {
  Genome g{};
  EXPECT_NO_THROW(check_genome(g));
  g = {1, -1, 1, -1, 1, -1, 1, -1, 1, -1};
  EXPECT_NO_THROW(check_genome(g));

  g = {};
  g[2] = 1.5f;
  expect_genome_rejected(g, "weight 3");
  g = {};
  g[0] = -1.0001f;
  expect_genome_rejected(g, "weight 1");
  g = {};
  g[9] = std::numeric_limits<float>::quiet_NaN();
  expect_genome_rejected(g, "weight 10");
  g = {};
  g[4] = std::numeric_limits<float>::infinity();
  expect_genome_rejected(g, "weight 5");
  g = {};
  g[5] = -std::numeric_limits<float>::infinity();
  expect_genome_rejected(g, "weight 6");
}

TEST(Controller, FormatGenomeWritesCommaSeparatedWeights) {
  const Genome g{0.5f, -0.25f, 1.0f, 0.0f, -1.0f, 0.75f, 0.125f, -0.5f, 0.25f, 0.1f};
  // 0.1f is 0.100000001490116...: nine significant digits.
  EXPECT_EQ(format_genome(g), "0.5,-0.25,1,0,-1,0.75,0.125,-0.5,0.25,0.100000001");
}

std::vector<float> parse_floats(const std::string& s) {
  std::vector<float> out;
  std::stringstream in(s);
  std::string cell;
  while (std::getline(in, cell, ',')) {
    char* end = nullptr;
    out.push_back(std::strtof(cell.c_str(), &end));
    EXPECT_EQ(*end, '\0') << cell;
  }
  return out;
}

TEST(Controller, FormatGenomeRoundTripsFloatsExactly) {
  // Values that need all nine digits, neighbours of round numbers, and the smallest floats.
  const Genome g{std::nextafter(1.0f, 0.0f),
                 std::nextafter(-1.0f, 0.0f),
                 1.0f / 3.0f,
                 -2.0f / 3.0f,
                 std::nextafter(0.1f, 1.0f),
                 std::numeric_limits<float>::denorm_min(),
                 -std::numeric_limits<float>::min(),
                 0.123456789f,
                 -0.0f,
                 0.987654321f};
  const std::vector<float> back = parse_floats(format_genome(g));
  ASSERT_EQ(back.size(), 10u);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(std::bit_cast<std::uint32_t>(back[i]), std::bit_cast<std::uint32_t>(g[i]))
        << "weight " << i << ": " << g[i] << " came back as " << back[i];
  }
}

} // namespace
} // namespace adea::sim
