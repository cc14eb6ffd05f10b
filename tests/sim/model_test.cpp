// The model's defaults are the paper's, and every out-of-range value is rejected naming its field.
#include "sim/model.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/config_error.hpp"

namespace adea::sim {
namespace {

using ::testing::HasSubstr;

double deg(double d) {
  return d * std::numbers::pi / 180.0;
}

TEST(Model, ProtoDefaultsAreThePapers) {
  const proto::SimConfig c;
  EXPECT_EQ(c.arena_diameter_mm(), 600.0f);
  EXPECT_EQ(c.body_radius_mm(), 35.0f);
  EXPECT_EQ(c.axle_mm(), 53.0f);
  EXPECT_EQ(c.max_wheel_speed_mm_s(), 128.0f);
  EXPECT_EQ(c.step_s(), 0.04f);
  EXPECT_EQ(c.evaluation_steps(), 1500u);
  EXPECT_EQ(c.clones(), 4u);
  EXPECT_EQ(c.sensor_table_size(), 0);
  EXPECT_EQ(c.motor_bias(), 0.3f);
  EXPECT_EQ(c.fitness(), proto::FITNESS_PRODUCT_OF_AVERAGES);
  // Where the paper is silent, the project's documented choices (sim_config.proto).
  EXPECT_EQ(c.start_clearance_mm(), 5.0f);
  EXPECT_EQ(c.sensor_aperture_deg(), 60.0f);
  EXPECT_EQ(c.sensor_noise_raw(), 20.0f);
  EXPECT_EQ(c.activation_full_scale_raw(), 500.0f);
}

TEST(Model, DefaultModelHasThePapersParameters) {
  const Model m = default_model();
  EXPECT_EQ(m.arena_radius_mm, 300.0f); // 600 mm diameter
  EXPECT_EQ(m.body_radius_mm, 35.0f);   // 70 mm e-puck
  EXPECT_EQ(m.axle_mm, 53.0f);
  EXPECT_EQ(m.max_wheel_speed_mm_s, 128.0f);
  EXPECT_EQ(m.step_s, 0.04f);
  EXPECT_EQ(m.evaluation_steps, 1500u); // 60 s
  EXPECT_EQ(m.clones, 4u);
  EXPECT_EQ(m.motor_bias, 0.3f); // +30 %
  EXPECT_EQ(m.fitness, FitnessReading::product_of_averages);
  EXPECT_EQ(m.start_clearance_mm, 5.0f);
  EXPECT_EQ(m.sensor_noise_raw, 20.0f);
  EXPECT_EQ(m.activation_full_scale_raw, 500.0f);
  EXPECT_FLOAT_EQ(m.activation_per_raw, 1.0f / 500.0f);
  EXPECT_NEAR(m.cos_half_aperture, std::cos(deg(30.0)), 1e-7); // 60 degree aperture
  // The real-robot calibration table of epuck.md, 70 mm long.
  EXPECT_EQ(m.sensor_table.range_mm(), 70.0f);
  EXPECT_EQ(m.sensor_table.points().size(), 10u);
  EXPECT_FLOAT_EQ(m.sensor_table.raw_at(10.0f), 1465.73f);
  // Farthest mount from the centre: ps6/ps1 at (22, +-25).
  EXPECT_NEAR(m.sensor_reach_mm, std::hypot(22.0, 25.0) + 70.0, 1e-4);
}

TEST(Model, SensorsAreInThePapersInputOrder) {
  // x1..x6 = ps7, ps6, ps5 (left, into h1), ps0, ps1, ps2 (right, into h2), with the edges of the
  // view at +- half the aperture.
  struct Expected {
    double x, y, angle_deg;
  };
  const Expected expected[6] = {{30, 10, 17.2},   {22, 25, 45.8},   {0, 31, 90},
                                {30, -10, -17.2}, {22, -25, -45.8}, {0, -31, -90}};
  for (const double aperture : {30.0, 60.0, 100.0}) {
    proto::SimConfig c;
    c.set_sensor_aperture_deg(static_cast<float>(aperture));
    const Model m = make_model(c);
    EXPECT_NEAR(m.cos_half_aperture, std::cos(deg(0.5 * aperture)), 1e-7);
    for (int k = 0; k < 6; ++k) {
      SCOPED_TRACE(::testing::Message() << "aperture " << aperture << " input " << k);
      const auto& s = m.sensors[k];
      const auto& e = expected[k];
      const double half = 0.5 * aperture;
      EXPECT_NEAR(s.position_mm.x, e.x, 1e-5);
      EXPECT_NEAR(s.position_mm.y, e.y, 1e-5);
      EXPECT_NEAR(s.axis.x, std::cos(deg(e.angle_deg)), 1e-6);
      EXPECT_NEAR(s.axis.y, std::sin(deg(e.angle_deg)), 1e-6);
      EXPECT_NEAR(s.left_edge.x, std::cos(deg(e.angle_deg + half)), 1e-6);
      EXPECT_NEAR(s.left_edge.y, std::sin(deg(e.angle_deg + half)), 1e-6);
      EXPECT_NEAR(s.right_edge.x, std::cos(deg(e.angle_deg - half)), 1e-6);
      EXPECT_NEAR(s.right_edge.y, std::sin(deg(e.angle_deg - half)), 1e-6);
    }
  }
}

TEST(Model, SetValuesAreCompiledIn) {
  proto::SimConfig c;
  c.set_arena_diameter_mm(1000.0f);
  c.set_body_radius_mm(70.0f); // twice the e-puck: mounts scale with it
  c.set_axle_mm(100.0f);
  c.set_evaluation_steps(10);
  c.set_clones(2);
  c.set_sensor_aperture_deg(60.0f);
  c.set_sensor_noise_raw(0.0f);
  c.set_motor_bias(-0.5f);
  c.set_activation_full_scale_raw(4095.0f);
  c.set_fitness(proto::FITNESS_AVERAGE_OF_PRODUCTS);
  const Model m = make_model(c);
  EXPECT_EQ(m.arena_radius_mm, 500.0f);
  EXPECT_EQ(m.body_radius_mm, 70.0f);
  EXPECT_EQ(m.axle_mm, 100.0f);
  EXPECT_EQ(m.evaluation_steps, 10u);
  EXPECT_EQ(m.clones, 2u);
  EXPECT_NEAR(m.cos_half_aperture, std::cos(deg(30.0)), 1e-7);
  EXPECT_EQ(m.sensor_noise_raw, 0.0f);
  EXPECT_EQ(m.motor_bias, -0.5f);
  EXPECT_EQ(m.activation_full_scale_raw, 4095.0f);
  EXPECT_FLOAT_EQ(m.activation_per_raw, 1.0f / 4095.0f);
  EXPECT_EQ(m.fitness, FitnessReading::average_of_products);
  EXPECT_NEAR(m.sensors[0].position_mm.x, 60.0, 1e-5); // ps7 (30, 10) scaled by 2
  EXPECT_NEAR(m.sensors[0].position_mm.y, 20.0, 1e-5);
  EXPECT_NEAR(m.sensor_reach_mm, 2.0 * std::hypot(22.0, 25.0) + 70.0, 1e-3);
}

// make_model(config after `edit`) throws ConfigError whose field() is `field`, naming the value.
void expect_rejected(const std::function<void(proto::SimConfig&)>& edit, const std::string& field,
                     const std::string& text = "") {
  proto::SimConfig c;
  edit(c);
  try {
    make_model(c);
    FAIL() << "accepted; expected a ConfigError on " << field;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_THAT(e.what(), HasSubstr(field + ":"));
    EXPECT_THAT(e.what(), HasSubstr(text));
  }
}

TEST(Model, RejectsOutOfRangeValuesNamingTheField) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  using C = proto::SimConfig;
  expect_rejected([](C& c) { c.set_evaluation_steps(0); }, "evaluation_steps", "is 0");
  expect_rejected([](C& c) { c.set_clones(17); }, "clones", "is 17");
  expect_rejected([](C& c) { c.set_clones(0); }, "clones", "is 0");
  expect_rejected([](C& c) { c.set_sensor_aperture_deg(-10.0f); }, "sensor_aperture_deg", "is -10");
  expect_rejected([](C& c) { c.set_sensor_aperture_deg(0.0f); }, "sensor_aperture_deg");
  expect_rejected([](C& c) { c.set_sensor_aperture_deg(180.0f); }, "sensor_aperture_deg");
  expect_rejected([](C& c) { c.set_arena_diameter_mm(0.0f); }, "arena_diameter_mm");
  expect_rejected([](C& c) { c.set_arena_diameter_mm(-600.0f); }, "arena_diameter_mm");
  expect_rejected([nan](C& c) { c.set_arena_diameter_mm(nan); }, "arena_diameter_mm");
  expect_rejected([inf](C& c) { c.set_arena_diameter_mm(inf); }, "arena_diameter_mm");
  expect_rejected([](C& c) { c.set_body_radius_mm(0.0f); }, "body_radius_mm");
  expect_rejected([](C& c) { c.set_axle_mm(0.0f); }, "axle_mm");
  expect_rejected([](C& c) { c.set_axle_mm(71.0f); }, "axle_mm"); // wider than the body
  expect_rejected([](C& c) { c.set_max_wheel_speed_mm_s(0.0f); }, "max_wheel_speed_mm_s");
  expect_rejected([](C& c) { c.set_step_s(0.0f); }, "step_s");
  expect_rejected([](C& c) { c.set_step_s(-0.04f); }, "step_s");
  expect_rejected([nan](C& c) { c.set_step_s(nan); }, "step_s");
  expect_rejected([](C& c) { c.set_start_clearance_mm(-1.0f); }, "start_clearance_mm");
  expect_rejected([](C& c) { c.set_sensor_noise_raw(-1.0f); }, "sensor_noise_raw");
  expect_rejected([](C& c) { c.set_sensor_noise_raw(5000.0f); }, "sensor_noise_raw");
  expect_rejected([](C& c) { c.set_activation_full_scale_raw(0.0f); }, "activation_full_scale_raw");
  expect_rejected([](C& c) { c.set_activation_full_scale_raw(-500.0f); },
                  "activation_full_scale_raw");
  expect_rejected([nan](C& c) { c.set_activation_full_scale_raw(nan); },
                  "activation_full_scale_raw");
  expect_rejected([](C& c) { c.set_motor_bias(1.5f); }, "motor_bias", "is 1.5");
  expect_rejected([](C& c) { c.set_motor_bias(-1.01f); }, "motor_bias");
  expect_rejected([nan](C& c) { c.set_motor_bias(nan); }, "motor_bias");
}

TEST(Model, RejectsAnArenaTooSmallForTheClones) {
  // 4 footprints of radius 35 + 2.5 cover more than a third of a 250 mm arena (5625 > 5208).
  expect_rejected([](proto::SimConfig& c) { c.set_arena_diameter_mm(250.0f); }, "clones",
                  "do not fit an arena of diameter 250");
  // The free disc vanishes: 40 mm radius minus 35 minus 5 clearance.
  expect_rejected(
      [](proto::SimConfig& c) {
        c.set_arena_diameter_mm(80.0f);
        c.set_clones(1);
      },
      "clones");
  // Just large enough: 4 * 37.5^2 = 5625 <= 131^2 / 3 = 5720.
  proto::SimConfig ok;
  ok.set_arena_diameter_mm(262.0f);
  EXPECT_NO_THROW(make_model(ok));
  // The most clones the default arena takes: 16 * 37.5^2 = 22500 <= 30000.
  ok.set_arena_diameter_mm(600.0f);
  ok.set_clones(16);
  EXPECT_NO_THROW(make_model(ok));
}

TEST(Model, AcceptsBoundaryValues) {
  proto::SimConfig c;
  c.set_clones(1);
  c.set_evaluation_steps(1);
  c.set_motor_bias(1.0f);
  c.set_sensor_noise_raw(0.0f);
  c.set_start_clearance_mm(0.0f);
  c.set_axle_mm(70.0f);
  c.set_sensor_aperture_deg(179.0f);
  EXPECT_NO_THROW(make_model(c));
  c.set_motor_bias(-1.0f);
  EXPECT_NO_THROW(make_model(c));
}

TEST(Model, RejectsABadSensorTableNamingThePoint) {
  expect_rejected(
      [](proto::SimConfig& c) {
        auto* a = c.add_sensor_table();
        a->set_distance_mm(0.0f);
        a->set_raw(4000.0f);
        auto* b = c.add_sensor_table();
        b->set_distance_mm(0.0f);
        b->set_raw(100.0f);
      },
      "sensor_table[1].distance_mm");
  // Raws are 12-bit readings, whatever the full scale (readings above it saturate).
  auto table = [](proto::SimConfig& c, float raw0) {
    auto* a = c.add_sensor_table();
    a->set_distance_mm(0.0f);
    a->set_raw(raw0);
    auto* b = c.add_sensor_table();
    b->set_distance_mm(30.0f);
    b->set_raw(0.0f);
  };
  expect_rejected([&](proto::SimConfig& c) { table(c, 4096.0f); }, "sensor_table[0].raw", "4096");
  expect_rejected([&](proto::SimConfig& c) { table(c, -1.0f); }, "sensor_table[0].raw");
  proto::SimConfig ok;
  ok.set_activation_full_scale_raw(1023.0f);
  table(ok, 4095.0f);
  EXPECT_NO_THROW(make_model(ok));
}

TEST(Model, ACsvFileNameIsAcceptedAndIgnored) {
  proto::SimConfig c;
  c.set_sensor_table_csv("some/file.csv");
  const Model m = make_model(c);
  EXPECT_EQ(m.sensor_table.range_mm(), 70.0f);
}

} // namespace
} // namespace adea::sim
