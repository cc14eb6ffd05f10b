// Differential-drive kinematics: every expected value is computed here from the geometry of the
// motion (straight line, turn in place, circular arc of radius R = axle/2 (vr+vl)/(vr-vl)),
// independently of the series/closed-form split inside advance_pose.
#include "sim/kinematics.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace adea::sim {
namespace {

constexpr float kAxle = 53.0f;
constexpr float kDt = 0.04f;

double norm(Vec2 v) {
  return std::hypot(static_cast<double>(v.x), static_cast<double>(v.y));
}

// The heading as an angle, in (-pi, pi].
double angle_of(Vec2 h) {
  return std::atan2(static_cast<double>(h.y), static_cast<double>(h.x));
}

// Wraps an angle into (-pi, pi].
double wrap(double a) {
  return std::remainder(a, 2.0 * std::numbers::pi);
}

// The centre of curvature of a body turning on radius R: R along the left normal of the heading
// (R < 0 puts it on the right, for a clockwise arc).
Vec2 centre_of_curvature(const Pose& p, double radius) {
  const auto r = static_cast<float>(radius);
  return {p.position_mm.x - r * p.heading.y, p.position_mm.y + r * p.heading.x};
}

TEST(Kinematics, EqualSpeedsDriveStraightAtTheRightSpeed) {
  // 128 mm/s for 1 s = 25 steps of 40 ms: 128 mm along the heading, heading unchanged.
  Pose pose;
  for (int i = 0; i < 25; ++i) {
    advance_pose(pose, 128.0f, 128.0f, kAxle, kDt);
  }
  EXPECT_NEAR(pose.position_mm.x, 128.0, 1e-3);
  EXPECT_EQ(pose.position_mm.y, 0.0f);
  EXPECT_EQ(pose.heading.x, 1.0f);
  EXPECT_EQ(pose.heading.y, 0.0f);
}

TEST(Kinematics, EqualSpeedsFollowAnArbitraryHeading) {
  const double a = 2.0; // radians, about 114.6 degrees
  Pose pose{{10.0f, -20.0f}, {static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a))}};
  const Vec2 h0 = pose.heading;
  for (int i = 0; i < 50; ++i) {
    advance_pose(pose, 64.0f, 64.0f, kAxle, kDt); // 2.56 mm per step, 128 mm in all
  }
  EXPECT_NEAR(pose.position_mm.x, 10.0 + 128.0 * std::cos(a), 1e-3);
  EXPECT_NEAR(pose.position_mm.y, -20.0 + 128.0 * std::sin(a), 1e-3);
  EXPECT_NEAR(pose.heading.x, h0.x, 1e-6);
  EXPECT_NEAR(pose.heading.y, h0.y, 1e-6);
}

TEST(Kinematics, NegativeEqualSpeedsDriveBackwards) {
  Pose pose;
  for (int i = 0; i < 25; ++i) {
    advance_pose(pose, -128.0f, -128.0f, kAxle, kDt);
  }
  EXPECT_NEAR(pose.position_mm.x, -128.0, 1e-3);
  EXPECT_EQ(pose.position_mm.y, 0.0f);
  EXPECT_EQ(pose.heading.x, 1.0f);
}

TEST(Kinematics, ZeroSpeedsStayPut) {
  Pose pose{{3.0f, 4.0f}, {0.6f, 0.8f}};
  advance_pose(pose, 0.0f, 0.0f, kAxle, kDt);
  EXPECT_EQ(pose.position_mm.x, 3.0f);
  EXPECT_EQ(pose.position_mm.y, 4.0f);
  EXPECT_NEAR(pose.heading.x, 0.6, 1e-7);
  EXPECT_NEAR(pose.heading.y, 0.8, 1e-7);
}

TEST(Kinematics, OppositeSpeedsTurnInPlaceWithoutDrift) {
  // Right wheel forward, left back: counter-clockwise (to the left) by 2 v dt / axle per step.
  const double per_step = 2.0 * 128.0 * 0.04 / 53.0; // 0.19321 rad
  Pose pose{{50.0f, -30.0f}, {1.0f, 0.0f}};
  advance_pose(pose, -128.0f, 128.0f, kAxle, kDt);
  EXPECT_EQ(pose.position_mm.x, 50.0f);
  EXPECT_EQ(pose.position_mm.y, -30.0f);
  EXPECT_NEAR(angle_of(pose.heading), per_step, 1e-6);

  for (int i = 1; i < 100; ++i) {
    advance_pose(pose, -128.0f, 128.0f, kAxle, kDt);
    ASSERT_EQ(pose.position_mm.x, 50.0f) << "step " << i;
    ASSERT_EQ(pose.position_mm.y, -30.0f) << "step " << i;
  }
  EXPECT_NEAR(wrap(angle_of(pose.heading) - 100.0 * per_step), 0.0, 1e-4);
  EXPECT_NEAR(norm(pose.heading), 1.0, 1e-6);
}

TEST(Kinematics, OppositeSpeedsTheOtherWayTurnClockwise) {
  const double per_step = 2.0 * 100.0 * 0.04 / 53.0;
  Pose pose;
  for (int i = 0; i < 10; ++i) {
    advance_pose(pose, 100.0f, -100.0f, kAxle, kDt);
  }
  EXPECT_EQ(pose.position_mm.x, 0.0f);
  EXPECT_EQ(pose.position_mm.y, 0.0f);
  EXPECT_NEAR(angle_of(pose.heading), -10.0 * per_step, 1e-5);
}

// Runs `steps` steps and checks, after each, that the centre of curvature has not moved and the
// body lies on the circle of radius |R| around it; then checks the total turn angle.
void expect_arc(float left, float right, float axle, float dt, int steps, double tolerance_mm) {
  const double radius = 0.5 * axle * (right + left) / (right - left);
  const double per_step = (right - left) / static_cast<double>(axle) * dt;
  const double a0 = 0.7;
  Pose pose{{20.0f, 10.0f}, {static_cast<float>(std::cos(a0)), static_cast<float>(std::sin(a0))}};
  const Vec2 centre = centre_of_curvature(pose, radius);
  for (int i = 1; i <= steps; ++i) {
    advance_pose(pose, left, right, axle, dt);
    const Vec2 c = centre_of_curvature(pose, radius);
    ASSERT_NEAR(c.x, centre.x, tolerance_mm) << "step " << i;
    ASSERT_NEAR(c.y, centre.y, tolerance_mm) << "step " << i;
    ASSERT_NEAR(norm(pose.position_mm - centre), std::fabs(radius), tolerance_mm) << "step " << i;
    ASSERT_NEAR(norm(pose.heading), 1.0, 1e-6) << "step " << i;
  }
  EXPECT_NEAR(wrap(angle_of(pose.heading) - a0 - steps * per_step), 0.0, 1e-3);
}

TEST(Kinematics, UnequalSpeedsFollowAnArcOfTheRightRadius) {
  // R = 53/2 * (128+64)/(128-64) = 79.5 mm, 0.0483 rad per step: 500 steps is 3.8 turns.
  expect_arc(64.0f, 128.0f, kAxle, kDt, 500, 2e-3);
}

TEST(Kinematics, ClockwiseArc) {
  // Left faster: R = 53/2 * (100+20)/(20-100) = -39.75 mm, centre on the right.
  expect_arc(100.0f, 20.0f, kAxle, kDt, 500, 2e-3);
}

TEST(Kinematics, ArcWithOneWheelStoppedPivotsOnThatWheel) {
  // R = axle / 2: the stopped left wheel is the centre and never moves.
  expect_arc(0.0f, 128.0f, kAxle, kDt, 300, 2e-3);
}

TEST(Kinematics, ArcWithLargeTurnAngleUsesTheClosedForm) {
  // Axle 5 mm: phi = (100-50)/5 * 0.04 = 0.4 rad per step, past the series' range.
  // R = 5/2 * 150/50 = 7.5 mm.
  expect_arc(50.0f, 100.0f, 5.0f, kDt, 1000, 1e-3);
  expect_arc(100.0f, 50.0f, 5.0f, kDt, 1000, 1e-3);
  // Near half a turn per step: phi = 3 rad, R = 5/2 * 125/75.
  expect_arc(25.0f, 100.0f, 1.0f, kDt, 200, 1e-3);
}

TEST(Kinematics, OneStepMatchesTheExactArcOnBothSidesOfTheSeriesLimit) {
  // From the origin heading +x, one step of turn phi on radius R ends at R (sin phi, 1 - cos phi)
  // with heading phi. Axle 1 mm and speeds chosen so phi straddles 0.25 rad.
  for (const double phi : {0.01, 0.1, 0.2499, 0.25, 0.2501, 0.4, 1.0, 2.0, 2.5, 3.1}) {
    const float right = 100.0f;
    const float left = static_cast<float>(right - phi / 0.04); // axle 1: phi = (r - l) dt
    const double exact_phi = (right - left) * static_cast<double>(kDt);
    const double radius = 0.5 * (right + left) / (right - left);
    Pose pose;
    advance_pose(pose, left, right, 1.0f, kDt);
    SCOPED_TRACE(phi);
    EXPECT_NEAR(pose.position_mm.x, radius * std::sin(exact_phi), 2e-5 * std::fabs(radius));
    EXPECT_NEAR(pose.position_mm.y, radius * (1.0 - std::cos(exact_phi)), 2e-5 * std::fabs(radius));
    EXPECT_NEAR(angle_of(pose.heading), exact_phi, 2e-6);
  }
}

TEST(Kinematics, ArcLengthPerStepIsTheMeanWheelSpeedTimesDt) {
  // The chord of one step is 2 R sin(phi / 2): for 64/128 mm/s, R = 79.5 mm, phi = 0.048302 rad.
  Pose pose;
  advance_pose(pose, 64.0f, 128.0f, kAxle, kDt);
  const double phi = 64.0 / 53.0 * 0.04;
  EXPECT_NEAR(norm(pose.position_mm), 2.0 * 79.5 * std::sin(phi / 2.0), 1e-5);
}

TEST(Kinematics, HeadingStaysUnitOverALongRun) {
  Pose pose;
  for (int i = 0; i < 100000; ++i) {
    advance_pose(pose, -37.0f, 113.0f, kAxle, kDt);
  }
  EXPECT_NEAR(norm(pose.heading), 1.0, 1e-6);
}

} // namespace
} // namespace adea::sim
