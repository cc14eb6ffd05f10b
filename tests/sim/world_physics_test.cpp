// The world's physics. Expected values are computed by hand here (in double, from the figures of
// docs/epuck.md typed in again), never by calling the code under test.
#include "sim/world_physics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "sim/config_error.hpp"
#include "sim/rng.hpp"

namespace adea::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr float kWall = 300.0f - 35.0f; // default arena radius - body radius: a touching centre

// Default world with all randomness switched off.
WorldParams quiet_params() {
  proto::WorldConfig c;
  c.set_sensor_noise_scale(0.0f);
  c.set_sensor_gain_sd(0.0f);
  c.set_motor_noise_sd(0.0f);
  c.set_wheel_gain_sd(0.0f);
  return make_world_params(c);
}

Pose at(double x, double y, double heading_deg = 0.0) {
  const double h = heading_deg * kPi / 180.0;
  return {{static_cast<float>(x), static_cast<float>(y)},
          {static_cast<float>(std::cos(h)), static_cast<float>(std::sin(h))}};
}

float length(Vec2 v) {
  return std::sqrt(norm2(v));
}

// The guarantee after every step: no body past the wall, no two bodies overlapping.
void expect_valid(const WorldPhysics& w, const char* when) {
  const float r = w.params().body_radius_mm;
  const float wall = w.params().arena_radius_mm - r;
  for (std::uint32_t i = 0; i < w.robots(); ++i) {
    const Vec2 p = w.pose(i).position_mm;
    ASSERT_LE(norm2(p), wall * wall) << when << ": robot " << i << " crosses the wall";
    for (std::uint32_t j = i + 1; j < w.robots(); ++j) {
      ASSERT_GE(norm2(p - w.pose(j).position_mm), 4.0f * r * r)
          << when << ": robots " << i << " and " << j << " overlap";
    }
  }
}

// Linear interpolation in the calibration column (distance_mm, raw) of docs/epuck.md.
double table_raw(double d) {
  static const double dist[] = {0, 5, 10, 15, 20, 30, 40, 50, 60, 70};
  static const double raw[] = {4095,   2133.33, 1465.73, 601.46, 383.84,
                               234.93, 158.03,  120,     104.09, 67.19};
  if (d >= 70.0) {
    return 0.0;
  }
  int i = 0;
  while (dist[i + 1] <= d) {
    ++i;
  }
  return raw[i] + (raw[i + 1] - raw[i]) * (d - dist[i]) / (dist[i + 1] - dist[i]);
}

// ---- The Gaussian draw of sim::Rng -----------------------------------------------------------

TEST(RngNormal, IsStandardAndDeterministic) {
  Rng a(5), b(5);
  constexpr int kN = 20000;
  double sum = 0.0, sum2 = 0.0;
  int beyond_two = 0;
  for (int i = 0; i < kN; ++i) {
    const double z = a.normal();
    ASSERT_EQ(z, b.normal());
    sum += z;
    sum2 += z * z;
    beyond_two += std::fabs(z) > 2.0;
  }
  const double mean = sum / kN;
  EXPECT_NEAR(mean, 0.0, 0.03); // 4 standard errors of 1/sqrt(20000)
  EXPECT_NEAR(std::sqrt(sum2 / kN - mean * mean), 1.0, 0.03);
  EXPECT_NEAR(beyond_two / double(kN), 0.0455, 0.006); // P(|z| > 2) of N(0, 1)
}

// normal_pair(): two standard Gaussians, uncorrelated, deterministic, and skip_normal_pair() moves
// the stream on exactly as a pair does.
TEST(RngNormal, PairsAreTwoIndependentStandardNormals) {
  Rng paired(9), again(9), skipping(9);
  constexpr int kN = 20000;
  double sum[2] = {0.0, 0.0}, sum2[2] = {0.0, 0.0}, cross = 0.0;
  int beyond_two = 0;
  for (int i = 0; i < kN; ++i) {
    float z[2], w[2];
    paired.normal_pair(z[0], z[1]);
    again.normal_pair(w[0], w[1]);
    ASSERT_EQ(z[0], w[0]);
    ASSERT_EQ(z[1], w[1]);
    skipping.skip_normal_pair();
    for (int m = 0; m < 2; ++m) {
      sum[m] += z[m];
      sum2[m] += static_cast<double>(z[m]) * z[m];
      beyond_two += std::fabs(z[m]) > 2.0f;
    }
    cross += static_cast<double>(z[0]) * z[1];
  }
  for (int m = 0; m < 2; ++m) {
    const double mean = sum[m] / kN;
    EXPECT_NEAR(mean, 0.0, 0.03) << "value " << m; // 4 standard errors of 1/sqrt(20000)
    EXPECT_NEAR(std::sqrt(sum2[m] / kN - mean * mean), 1.0, 0.03) << "value " << m;
  }
  EXPECT_NEAR(cross / kN, 0.0, 0.03);                  // E[ab] of independent normals
  EXPECT_NEAR(beyond_two / (2.0 * kN), 0.0455, 0.005); // P(|z| > 2) of N(0, 1)
  EXPECT_EQ(skipping.next_u64(), paired.next_u64());   // the same place in the stream
}

// ---- Parameters -------------------------------------------------------------------------------

TEST(WorldParams, DefaultsAreTheConfigsAndAllEightSensors) {
  const WorldParams p = make_world_params(proto::WorldConfig{});
  EXPECT_FLOAT_EQ(p.arena_radius_mm, 300.0f);
  EXPECT_FLOAT_EQ(p.tick_s, 0.04f);
  EXPECT_EQ(p.max_wheel_speed_steps_s, 1000);
  EXPECT_FLOAT_EQ(p.ir_gene_air_time_s, 0.062f);
  // cos(30 degrees) for the 60-degree aperture.
  EXPECT_NEAR(p.cos_half_aperture, std::sqrt(3.0) / 2.0, 1e-6);
  // ps3 (rear right): (-30, -15) at -151.5 degrees.
  EXPECT_FLOAT_EQ(p.sensors[3].position_mm.x, -30.0f);
  EXPECT_FLOAT_EQ(p.sensors[3].position_mm.y, -15.0f);
  EXPECT_NEAR(p.sensors[3].axis.x, std::cos(-151.5 * kPi / 180.0), 1e-6);
  // Reach: the farthest mounts, ps3/ps4 at sqrt(30^2 + 15^2) = 33.54 mm, plus the table's 70 mm.
  EXPECT_NEAR(p.sensor_reach_mm, std::sqrt(30.0 * 30.0 + 15.0 * 15.0) + 70.0, 1e-4);
}

void expect_rejected(const proto::WorldConfig& c, const std::string& field) {
  try {
    make_world_params(c);
    ADD_FAILURE() << "accepted a bad " << field;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

TEST(WorldParams, RejectsOutOfRangeFieldsByName) {
  proto::WorldConfig c;
  c.set_ir_loss_probability(1.5f);
  expect_rejected(c, "world.ir_loss_probability");
  c = {};
  c.set_tick_s(0.0f);
  expect_rejected(c, "world.tick_s");
  c = {};
  c.set_arena_diameter_mm(60.0f); // smaller than a body
  expect_rejected(c, "world.arena_diameter_mm");
  c = {};
  c.set_sensor_noise_scale(-1.0f);
  expect_rejected(c, "world.sensor_noise_scale");
  c = {};
  c.set_ir_gene_period_s(0.05f); // shorter than the 0.062 s a gene takes on air
  expect_rejected(c, "world.ir_gene_period_s");
  c = {};
  c.set_max_wheel_speed_steps_s(0);
  expect_rejected(c, "world.max_wheel_speed_steps_s");
  c = {};
  c.set_axle_mm(80.0f); // wider than the 70 mm body
  expect_rejected(c, "world.axle_mm");
  c = {};
  c.set_ir_messages_per_gene(0);
  expect_rejected(c, "world.ir_messages_per_gene");
}

// Durations become the runtime's nanosecond timers: below 1 ns one rounds to nothing (a timer
// firing forever at one instant), and a microsecond's tick would run a generation for hours.
TEST(WorldParams, DurationsBelowAMillisecondAreRefused) {
  for (const float tick : {1e-10f, 1e-6f, 0.0009f}) {
    proto::WorldConfig c;
    c.set_tick_s(tick);
    expect_rejected(c, "world.tick_s");
    try {
      robot_timing(c); // what adea-robot checks: the same refusal
      ADD_FAILURE() << "robot_timing accepted tick_s " << tick;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field(), "world.tick_s");
    }
  }
  proto::WorldConfig c;
  c.set_tick_s(0.001f);
  EXPECT_EQ(make_world_params(c).tick_s, 0.001f);
  // A gene period may be as short as its air time: the air time is bounded instead.
  c = {};
  c.set_ir_message_air_time_s(1e-10f);
  c.set_ir_gene_period_s(1e-9f);
  expect_rejected(c, "world.ir_message_air_time_s");
}

// The world's contact grid holds (arena / cell)^2 cells, a cell being body radius + sensor
// reach: a tiny body with a tiny sensor table must not ask for 10^11 of them.
TEST(WorldParams, AnArenaOfTooManyGridCellsIsRefused) {
  proto::WorldConfig c;
  c.set_body_radius_mm(0.01f);
  c.set_axle_mm(0.01f);
  const SensorTable tiny({{0.0f, 4000.0f, 0.0f}, {0.01f, 100.0f, 0.0f}}, epuck::kRawFullScale);
  try {
    make_world_params(c, tiny);
    ADD_FAILURE() << "a grid of 20000 x 20000 cells accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "world.arena_diameter_mm");
    EXPECT_NE(std::string(e.what()).find("grid"), std::string::npos) << e.what();
  }
  c.set_arena_diameter_mm(20.0f); // 20 mm / 0.03 mm: under 700 cells a side
  EXPECT_NO_THROW(WorldPhysics(make_world_params(c, tiny), 1, 1));
  // The largest arena on the default body and table is far from the bound.
  c = {};
  c.set_arena_diameter_mm(100000.0f);
  EXPECT_NO_THROW(make_world_params(c));
}

// ---- Start poses ------------------------------------------------------------------------------

TEST(WorldStart, PosesAreInsideApartDeterministicAndSeeded) {
  const WorldParams p = make_world_params(proto::WorldConfig{});
  const WorldPhysics a(p, 16, 7);
  const WorldPhysics b(p, 16, 7);
  const WorldPhysics c(p, 16, 8);
  ASSERT_EQ(a.robots(), 16u);
  EXPECT_EQ(a.tick(), 0u);
  expect_valid(a, "start");
  expect_valid(c, "start");
  int differing = 0;
  for (std::uint32_t i = 0; i < 16; ++i) {
    EXPECT_EQ(a.pose(i).position_mm.x, b.pose(i).position_mm.x);
    EXPECT_EQ(a.pose(i).position_mm.y, b.pose(i).position_mm.y);
    EXPECT_EQ(a.pose(i).heading.x, b.pose(i).heading.x);
    EXPECT_NEAR(norm2(a.pose(i).heading), 1.0f, 1e-5f);
    differing += a.pose(i).position_mm.x != c.pose(i).position_mm.x;
  }
  EXPECT_EQ(differing, 16);
}

TEST(WorldStart, RobotsDifferInTheirGains) {
  const WorldPhysics w(make_world_params(proto::WorldConfig{}), 4, 7);
  EXPECT_NE(w.sensor_gain(0), w.sensor_gain(1));
  EXPECT_NEAR(w.sensor_gain(0), 1.0f, 0.3f); // 1 + N(0, 0.05): 6 s.d.
}

TEST(WorldStart, TooDenseIsAConfigErrorNotALoop) {
  const WorldParams p = make_world_params(proto::WorldConfig{});
  // 0.4 x 265^2 / 35^2 = 22.9: 22 bodies are placed, 23 are refused.
  EXPECT_NO_THROW(WorldPhysics(p, 22, 1));
  try {
    WorldPhysics(p, 23, 1);
    ADD_FAILURE() << "23 bodies accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "world.arena_diameter_mm");
  }
}

// The swarm asks before it builds anything, by the test the constructor applies.
TEST(WorldStart, TheFitCheckIsTheConstructorsAndNeedsNoBodies) {
  proto::WorldConfig c;
  for (const float arena : {600.0f, 1000.0f, 3000.0f}) {
    c.set_arena_diameter_mm(arena);
    const WorldParams p = make_world_params(c);
    for (std::uint32_t n = 1; n < 400; n += 7) {
      bool fits = true;
      try {
        check_bodies_fit(p, n);
      } catch (const ConfigError& e) {
        EXPECT_EQ(e.field(), "world.arena_diameter_mm");
        fits = false;
      }
      bool built = true;
      try {
        WorldPhysics(p, n, 1);
      } catch (const ConfigError&) {
        built = false;
      }
      EXPECT_EQ(fits, built) << n << " bodies in " << arena << " mm";
    }
  }
  EXPECT_THROW(check_bodies_fit(make_world_params(proto::WorldConfig{}), 100000), ConfigError);
}

TEST(WorldStart, ThousandRobotsInALargeArena) {
  proto::WorldConfig c;
  c.set_arena_diameter_mm(6000.0f); // 1000 x 35^2 / 2965^2 = 0.14 coverage
  WorldPhysics w(make_world_params(c), 1000, 3);
  expect_valid(w, "start");
  std::vector<WheelSpeeds> go(1000, {600, 500});
  for (int t = 0; t < 20; ++t) {
    w.step(go);
  }
  expect_valid(w, "after 20 ticks");
}

// ---- Driving ----------------------------------------------------------------------------------

TEST(WorldDrive, StraightDriveMovesExactlySpeedTimesStepTimesTick) {
  WorldPhysics w(quiet_params(), 1, 1);
  w.set_pose(0, at(-200, 0));
  // 500 steps/s x 0.128 mm/step x 0.04 s = 2.56 mm per tick, accumulated in float as the world.
  const float per_tick = 500.0f * 0.128f * 0.04f;
  float x = -200.0f;
  for (int t = 0; t < 50; ++t) {
    w.step({{500, 500}});
    x += per_tick;
    EXPECT_EQ(w.pose(0).position_mm.x, x);
    EXPECT_EQ(w.pose(0).position_mm.y, 0.0f);
  }
  EXPECT_EQ(w.tick(), 50u);
  EXPECT_NEAR(w.pose(0).position_mm.x, -200.0 + 50 * 2.56, 1e-3);
}

TEST(WorldDrive, SpeedsAreClampedToTheMaximum) {
  WorldPhysics w(quiet_params(), 1, 1);
  w.set_pose(0, at(-200, 0));
  w.step({{5000, 5000}}); // clamped to 1000 steps/s: 1000 x 0.128 x 0.04 = 5.12 mm
  EXPECT_NEAR(w.pose(0).position_mm.x, -200.0 + 5.12, 1e-4);
}

TEST(WorldDrive, MotorNoiseAndGainsChangeTheMotion) {
  proto::WorldConfig c;
  c.set_motor_noise_sd(0.05f);
  WorldPhysics w(make_world_params(c), 1, 1);
  w.set_pose(0, at(-200, 0));
  w.step({{500, 500}});
  const Vec2 p = w.pose(0).position_mm;
  EXPECT_NE(p.x, -200.0f + 2.56f);
  EXPECT_NEAR(p.x, -200.0f + 2.56f, 2.56f * 0.5f); // 1 + N(0, 0.05) with gains: well inside
  EXPECT_NE(p.y, 0.0f);                            // unequal wheels turn the body
}

TEST(WorldDrive, DrivingStraightAtTheWallEndsTouchingIt) {
  WorldPhysics w(quiet_params(), 1, 1);
  w.set_pose(0, at(0, 0));
  for (int t = 0; t < 100; ++t) { // 265 mm at 4.096 mm/tick takes 65 ticks
    w.step({{800, 800}});
    expect_valid(w, "wall approach");
  }
  EXPECT_NEAR(w.pose(0).position_mm.x, kWall, 1e-2);
  EXPECT_LE(w.pose(0).position_mm.x, kWall);
  EXPECT_EQ(w.pose(0).position_mm.y, 0.0f);
}

TEST(WorldDrive, HittingTheWallAtAnAngleSlidesAlongIt) {
  WorldPhysics w(quiet_params(), 1, 1);
  // From (200, 0) heading 45 degrees the centre meets the 265 mm circle after 82.7 mm, at polar
  // angle 12.7 degrees; the wall's tangent then carries sin(45 - 12.7) x 2.56 = 1.37 mm per tick.
  w.set_pose(0, at(200, 0, 45));
  int t = 0;
  while (length(w.pose(0).position_mm) < kWall - 0.01f) {
    w.step({{500, 500}});
    expect_valid(w, "approach");
    ASSERT_LT(++t, 60) << "never reached the wall";
  }
  const Vec2 contact = w.pose(0).position_mm;
  EXPECT_NEAR(std::atan2(contact.y, contact.x) * 180.0 / kPi, 12.7, 1.5);
  for (int k = 0; k < 10; ++k) {
    const Vec2 before = w.pose(0).position_mm;
    w.step({{500, 500}});
    expect_valid(w, "sliding");
    const Vec2 after = w.pose(0).position_mm;
    EXPECT_NEAR(length(after), kWall, 1e-2); // stays on the wall
    // Moves along it, by less than the free 2.56 mm and more than the 45-degree limit's 0.
    EXPECT_GT(std::atan2(after.y, after.x), std::atan2(before.y, before.x));
    EXPECT_GT(length(after - before), 0.5f);
    EXPECT_LT(length(after - before), 2.56f);
  }
}

TEST(WorldDrive, ABodyAgainstTheWallStillTurns) {
  WorldPhysics w(quiet_params(), 1, 1);
  w.set_pose(0, at(kWall, 0));
  for (int t = 0; t < 10; ++t) {
    w.step({{800, 400}}); // forward into the wall, turning right
    expect_valid(w, "turning at the wall");
  }
  EXPECT_LT(w.pose(0).heading.y, -0.2f); // 10 x (400 - 800) x 0.128 / 53 x 0.04 = -0.39 rad
}

TEST(WorldDrive, HeadOnRobotsStopTouching) {
  WorldPhysics w(quiet_params(), 2, 1);
  w.set_poses({at(-100, 0, 0), at(100, 0, 180)});
  for (int t = 0; t < 40; ++t) { // 130 mm gap, closing at 8.19 mm per tick: contact at tick 16
    w.step({{800, 800}, {800, 800}});
    expect_valid(w, "head-on");
  }
  EXPECT_NEAR(w.pose(0).position_mm.x, -35.0f, 1e-2);
  EXPECT_NEAR(w.pose(1).position_mm.x, 35.0f, 1e-2);
  EXPECT_NEAR(w.pose(1).position_mm.x - w.pose(0).position_mm.x, 70.0f, 1e-2);
}

TEST(WorldDrive, ARobotDrivenIntoOneAtRestStopsWithoutPushingIt) {
  WorldPhysics w(quiet_params(), 2, 1);
  w.set_poses({at(-100, 0, 0), at(50, 0, 90)});
  for (int t = 0; t < 40; ++t) {
    w.step({{800, 800}, {0, 0}});
    expect_valid(w, "push");
  }
  EXPECT_EQ(w.pose(1).position_mm.x, 50.0f);
  EXPECT_EQ(w.pose(1).position_mm.y, 0.0f);
  EXPECT_NEAR(w.pose(0).position_mm.x, -20.0f, 1e-2);
}

TEST(WorldDrive, LongRandomRunNeverOverlapsNorCrossesTheWall) {
  WorldPhysics w(make_world_params(proto::WorldConfig{}), 8, 11);
  Rng pick(99);
  std::vector<WheelSpeeds> commands(8);
  int contacts = 0;
  float travelled = 0.0f;
  for (int t = 0; t < 2000; ++t) {
    if (t % 25 == 0) {
      for (auto& c : commands) {
        c = {static_cast<int>(pick.below(2001)) - 1000, static_cast<int>(pick.below(2001)) - 1000};
      }
    }
    const Vec2 before = w.pose(0).position_mm;
    w.step(commands);
    travelled += length(w.pose(0).position_mm - before);
    expect_valid(w, "random run");
    if (::testing::Test::HasFatalFailure()) {
      FAIL() << "at tick " << t;
    }
    for (std::uint32_t i = 0; i < 8; ++i) {
      contacts += length(w.pose(i).position_mm) > kWall - 0.1f;
      for (std::uint32_t j = i + 1; j < 8; ++j) {
        contacts += length(w.pose(i).position_mm - w.pose(j).position_mm) < 70.1f;
      }
    }
  }
  EXPECT_GT(contacts, 100);     // the run did test contacts
  EXPECT_GT(travelled, 500.0f); // and bodies did move
}

// ---- Sensing ----------------------------------------------------------------------------------

TEST(WorldSense, FacingTheWallReadsTheTableAtTheHandComputedDistance) {
  WorldPhysics w(quiet_params(), 1, 1);
  w.set_pose(0, at(245, 0)); // a 20 mm gap between body and wall
  const auto r = w.sense(0);
  // ps7 at (245 + 30, 10), axis 17.2 degrees; the wall's nearest point lies outward, at 2.1
  // degrees, inside the 30-degree half aperture: distance 300 - |(275, 10)| = 24.82 mm.
  const double d7 = 300.0 - std::sqrt(275.0 * 275.0 + 10.0 * 10.0);
  EXPECT_NEAR(r[7], table_raw(d7), 1.0); // 312
  EXPECT_NEAR(r[0], table_raw(d7), 1.0); // the mirror image
  // ps1 at (245 + 22, -25), axis -45.8 degrees: the outward direction (-5.3 degrees) is outside
  // the view, so the nearest visible wall lies along the left edge at -15.8 degrees.
  const double e = -15.8 * kPi / 180.0, ux = std::cos(e), uy = std::sin(e);
  const double b = 267.0 * ux - 25.0 * uy, c = 267.0 * 267.0 + 25.0 * 25.0 - 300.0 * 300.0;
  const double d1 = -b + std::sqrt(b * b - c); // 32.3 mm
  EXPECT_NEAR(r[1], table_raw(d1), 1.0);
  EXPECT_NEAR(r[6], table_raw(d1), 1.0);
  // ps2/ps5 (sideways: the nearer edge at -60 meets the wall 77 mm away) and ps3/ps4 (rear).
  EXPECT_EQ(r[2], 0);
  EXPECT_EQ(r[3], 0);
  EXPECT_EQ(r[4], 0);
  EXPECT_EQ(r[5], 0);
}

TEST(WorldSense, ARobotInFrontIsSeen) {
  WorldPhysics w(quiet_params(), 2, 1);
  w.set_poses({at(0, 0), at(100, 0, 90)});
  const auto r = w.sense(0);
  // ps0 at (30, -10): B's centre lies at (70, 10), 8.1 degrees, 25.3 from the axis (inside):
  // distance |(70, 10)| - 35 = 35.71 mm. The wall is 268 mm away.
  const double d = std::sqrt(70.0 * 70.0 + 10.0 * 10.0) - 35.0;
  EXPECT_NEAR(r[0], table_raw(d), 1.0); // 191
  EXPECT_NEAR(r[7], table_raw(d), 1.0);
  EXPECT_EQ(r[3], 0);
  EXPECT_EQ(r[4], 0);
  // B heads +y, so its ps5 (left, +90 degrees) sits at (100 - 31, 0) facing -x, straight at A:
  // the gap to A's disc is 69 - 35 = 34 mm. Its ps2 faces +x, away from A.
  const auto rb = w.sense(1);
  EXPECT_NEAR(rb[5], table_raw(34.0), 1.0);
  EXPECT_EQ(rb[2], 0);
}

TEST(WorldSense, SensorGainScalesTheReading) {
  proto::WorldConfig c;
  c.set_sensor_noise_scale(0.0f); // gain sd stays at its default 0.05
  WorldPhysics w(make_world_params(c), 1, 5);
  w.set_pose(0, at(245, 0));
  const double d7 = 300.0 - std::sqrt(275.0 * 275.0 + 10.0 * 10.0);
  EXPECT_NE(w.sensor_gain(0), 1.0f);
  EXPECT_NEAR(w.sense(0)[7], table_raw(d7) * w.sensor_gain(0), 1.0);
}

TEST(WorldSense, NoiseVariesAroundTheTableWithItsDeviation) {
  proto::WorldConfig c;
  c.set_sensor_gain_sd(0.0f);
  c.set_motor_noise_sd(0.0f);
  WorldPhysics w(make_world_params(c), 1, 21);
  w.set_pose(0, at(245, 0));
  const double d7 = 300.0 - std::sqrt(275.0 * 275.0 + 10.0 * 10.0);
  const double mean_expected = table_raw(d7);
  // Noise fraction at 24.82 mm between 0.01472 (20 mm) and 0.0241 (30 mm): 0.0192, s.d. 6.0.
  const double sd_expected = (0.01472 + (0.0241 - 0.01472) * (d7 - 20.0) / 10.0) * mean_expected;
  constexpr int kN = 400;
  double sum = 0.0, sum2 = 0.0;
  for (int t = 0; t < kN; ++t) {
    const double v = w.sense(0)[7];
    sum += v;
    sum2 += v * v;
    w.step({{0, 0}}); // standing still: only the tick, hence the noise stream, changes
  }
  const double mean = sum / kN;
  const double sd = std::sqrt(sum2 / kN - mean * mean);
  EXPECT_NEAR(mean, mean_expected, 4.0 * sd_expected / std::sqrt(kN) + 0.5);
  EXPECT_GT(sd, 0.75 * sd_expected);
  EXPECT_LT(sd, 1.25 * sd_expected);
}

TEST(WorldSense, SameSeedAndTickGiveTheSameReadings) {
  const WorldParams p = make_world_params(proto::WorldConfig{});
  WorldPhysics a(p, 4, 3);
  WorldPhysics b(p, 4, 3);
  WorldPhysics other(p, 4, 4);
  const std::vector<Pose> layout{at(245, 0), at(0, 0, 0), at(100, 0), at(-200, 0)};
  a.set_poses(layout);
  b.set_poses(layout);
  other.set_poses(layout);
  EXPECT_EQ(a.sense(0), a.sense(0)); // calling twice changes nothing
  EXPECT_EQ(a.sense(0), b.sense(0));
  EXPECT_EQ(a.sense(1), b.sense(1));
  EXPECT_NE(a.sense(0), other.sense(0)); // another seed: other noise and gains
  // The order of calls does not matter: b asks robot 1 first.
  const std::vector<WheelSpeeds> still(4);
  a.step(still);
  b.step(still);
  const auto b1 = b.sense(1);
  const auto b0 = b.sense(0);
  EXPECT_EQ(a.sense(0), b0);
  EXPECT_EQ(a.sense(1), b1);
}

// ---- Neighbours and placement -----------------------------------------------------------------

TEST(WorldNeighbours, ExactSetForHandPlacedRobots) {
  WorldPhysics w(quiet_params(), 4, 1);
  w.set_poses({at(0, 0), at(141, 0), at(0, 139), at(-100, 0)});
  std::vector<std::uint32_t> out{42};
  w.neighbours(0, 140.0f, out);
  EXPECT_EQ(out, (std::vector<std::uint32_t>{2, 3})); // 139 and 100 in, 141 out
  w.neighbours(1, 140.0f, out);                       // from (141, 0): 141, 198, 241
  EXPECT_TRUE(out.empty());
  w.neighbours(3, 250.0f, out); // from (-100, 0): 100, 171, 241
  EXPECT_EQ(out, (std::vector<std::uint32_t>{0, 1, 2}));
}

TEST(WorldPlacement, SetPoseRejectsOverlapsAndTheWall) {
  WorldPhysics w(quiet_params(), 2, 1);
  w.set_poses({at(0, 0), at(100, 0)});
  EXPECT_THROW(w.set_pose(1, at(69, 0)), std::invalid_argument);
  EXPECT_THROW(w.set_pose(1, at(266, 0)), std::invalid_argument);
  EXPECT_THROW(w.set_poses({at(0, 0), at(0, 60)}), std::invalid_argument);
  EXPECT_EQ(w.pose(1).position_mm.x, 100.0f); // a refused layout changes nothing
  w.set_pose(1, at(70, 0));                   // touching is allowed
  EXPECT_EQ(w.pose(1).position_mm.x, 70.0f);
  EXPECT_THROW(w.step({}), std::invalid_argument);
}

} // namespace
} // namespace adea::sim
