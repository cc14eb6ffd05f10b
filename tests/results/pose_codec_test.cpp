// The world record's pose encoding: quantisation within its stated bounds, blocks that decode to
// exactly what was encoded, and a decoder that refuses garbage, truncation and lying length
// prefixes with PoseDecodeError (never a crash, never an allocation beyond the BLOB's reach).
#include "results/pose_codec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "sim/rng.hpp"

namespace adea::results {
namespace {

constexpr double kPi = std::numbers::pi;

std::string encode(const std::vector<QuantPose>& poses) {
  PoseBlockEncoder e;
  for (const auto& p : poses) {
    e.add(p);
  }
  return deflate_planes(e.take_planes());
}

// A body driving round the arena's centre, turning through +-pi many times.
std::vector<QuantPose> circling(int n) {
  std::vector<QuantPose> out;
  for (int i = 0; i < n; ++i) {
    const double a = 0.05 * i;
    out.push_back(quantise_pose(static_cast<float>(200 * std::cos(a)),
                                static_cast<float>(200 * std::sin(a)),
                                static_cast<float>(-std::sin(a)), static_cast<float>(std::cos(a))));
  }
  return out;
}

TEST(PoseCodec, QuantisesToATenthOfAMillimetreAndHeadingFromTheXAxis) {
  const QuantPose p = quantise_pose(-123.456f, 78.91f, 0.0f, -2.0f); // heading -pi/2
  EXPECT_NEAR(x_mm(p), -123.5, 1e-9);
  EXPECT_NEAR(y_mm(p), 78.9, 1e-9);
  EXPECT_NEAR(heading_rad(p), -kPi / 2, 1e-9);
  // pi itself is the wrap point: it decodes as -pi, the same direction.
  EXPECT_NEAR(heading_rad(quantise_pose(0, 0, -1.0f, 0.0f)), -kPi, 1e-9);
  EXPECT_NEAR(heading_rad(quantise_pose(0, 0, 1.0f, 1.0f)), kPi / 4, 2 * kPi / 8192);
}

// quantise_pose() takes a rough angle where it decides the step: every heading, those just
// either side of a half step above all, quantises as lround(atan2 / step) in double, the
// encoding's definition.
TEST(PoseCodec, HeadingStepsAreExactlyTheRoundedAtan2) {
  const double step = 2.0 * kPi / 8192;
  const auto reference = [&](float hx, float hy) {
    const long s = std::lround(std::atan2(static_cast<double>(hy), static_cast<double>(hx)) / step);
    return static_cast<std::int32_t>((s % 8192 + 8192) % 8192);
  };
  sim::Rng rng(7);
  const auto turn = [&] { return kPi * (2.0 * rng.uniform01_double() - 1.0); };
  int checked = 0;
  for (int i = 0; i < 200000; ++i) {
    // Random headings, and headings a few float ulps either side of every half step.
    const double a = i % 2 == 0 ? turn() : (std::floor(turn() / step) + 0.5) * step;
    for (const double nudge : {0.0, -1e-7, 1e-7}) {
      const float hx = static_cast<float>(std::cos(a + nudge));
      const float hy = static_cast<float>(std::sin(a + nudge));
      ASSERT_EQ(quantise_pose(0, 0, hx, hy).heading, reference(hx, hy))
          << "heading (" << hx << ", " << hy << ")";
      ++checked;
    }
  }
  // The axes and diagonals, either sign, and headings that are not unit vectors.
  for (const auto& [hx, hy] : std::vector<std::pair<float, float>>{{1, 0},
                                                                   {-1, 0},
                                                                   {0, 1},
                                                                   {0, -1},
                                                                   {-1, -0.0f},
                                                                   {3, 3},
                                                                   {-2, 2},
                                                                   {1e-3f, -5},
                                                                   {-7, 1e-4f}}) {
    EXPECT_EQ(quantise_pose(0, 0, hx, hy).heading, reference(hx, hy)) << hx << ", " << hy;
  }
  EXPECT_EQ(checked, 600000);
}

TEST(PoseCodec, BlocksDecodeToExactlyWhatWasEncoded) {
  for (const int n : {0, 1, 2, 3, 1500}) {
    const auto poses = circling(n);
    EXPECT_EQ(decode_pose_block(encode(poses), static_cast<std::uint32_t>(n)), poses) << n;
  }
  // Extremes of the 32-bit range and headings jumping across the wrap.
  const std::vector<QuantPose> wild = {{INT32_MAX, INT32_MIN, 0},
                                       {INT32_MIN, INT32_MAX, 8191},
                                       {0, 0, 1},
                                       {INT32_MAX, INT32_MAX, 4096}};
  EXPECT_EQ(decode_pose_block(encode(wild), 4), wild);
}

TEST(PoseCodec, AMinuteOfSteadyDrivingTakesAboutAByteASample) {
  const auto poses = circling(1500);
  EXPECT_LT(encode(poses).size(), 1500u * 2); // far below the 12 bytes of three int32
}

TEST(PoseCodec, GarbageIsRefusedNotDecoded) {
  EXPECT_THROW(decode_pose_block("", 1), PoseDecodeError);
  EXPECT_THROW(
      decode_pose_block(std::string("\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff", 11), 1),
      PoseDecodeError);                                                // an overlong varint
  EXPECT_THROW(decode_pose_block("\x03garbage!", 1), PoseDecodeError); // not zlib
  sim::Rng rng(1234);
  for (int k = 0; k < 2000; ++k) {
    std::string blob(rng.below(64), '\0');
    for (char& c : blob) {
      c = static_cast<char>(rng.below(256));
    }
    try {
      const auto poses = decode_pose_block(blob, static_cast<std::uint32_t>(rng.below(40)));
      for (const auto& p : poses) {
        ASSERT_GE(p.heading, 0);
        ASSERT_LT(p.heading, kHeadingSteps);
      }
    } catch (const PoseDecodeError&) {
    }
  }
}

TEST(PoseCodec, EveryTruncationAndEveryWrongSampleCountIsRefused) {
  const std::string blob = encode(circling(100));
  for (std::size_t n = 0; n < blob.size(); ++n) {
    EXPECT_THROW(decode_pose_block(blob.substr(0, n), 100), PoseDecodeError) << n;
  }
  EXPECT_THROW(decode_pose_block(blob, 99), PoseDecodeError);
  EXPECT_THROW(decode_pose_block(blob, 101), PoseDecodeError);
  EXPECT_THROW(decode_pose_block(blob + "x", 100), PoseDecodeError);
}

TEST(PoseCodec, ALyingLengthPrefixAllocatesNothingHuge) {
  // 2^40 bytes of planes claimed for four billion samples, behind a few bytes of stream: refused
  // before anything of that size is allocated.
  std::string blob;
  std::uint64_t u = std::uint64_t{1} << 40;
  while (u >= 0x80) {
    blob.push_back(static_cast<char>((u & 0x7f) | 0x80));
    u >>= 7;
  }
  blob.push_back(static_cast<char>(u));
  blob += "\x78\x9c\x03\x00\x00\x00\x00\x01";
  EXPECT_THROW(decode_pose_block(blob, 4000000000u), PoseDecodeError);
}

} // namespace
} // namespace adea::results
