// WorldPhysics::sense() against the plainest reading of its contract: every sensor placed, the
// wall and then every other body looked at (all pairs, no grid, no culling), and the noise drawn
// from the stream (seed, robot, world, sensing | tick) sensor by sensor. The readings must agree
// to the bit in layouts made to be awkward: bodies against the wall and touching each other,
// packed clusters, and layouts the physics itself produced by pushing bodies together.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "sim/rng.hpp"
#include "sim/sensor_geometry.hpp"
#include "sim/world_physics.hpp"

namespace adea::sim {
namespace {

// The sensing stream's counter: WorldStream::sensing (3) in the top byte, the tick below (part
// of the world's reproducibility contract, sim/world_physics.cpp).
std::uint64_t sensing_counter(std::uint64_t tick) {
  return (std::uint64_t{3} << 56) | tick;
}

ProximityReadings reference_sense(const WorldPhysics& w, std::uint64_t seed, std::uint32_t robot) {
  const WorldParams& p = w.params();
  const float range = p.table.range_mm();
  Rng rng(derive_seed(seed, robot, StreamPurpose::world, sensing_counter(w.tick())));
  ProximityReadings out{};
  float z[8];
  for (std::size_t k = 0; k < 8; k += 2) {
    rng.normal_pair(z[k], z[k + 1]); // sensors 2m and 2m+1 take the m-th pair, drawn for all
  }
  for (std::size_t k = 0; k < out.size(); ++k) {
    const FieldOfView fov = place_sensor(p.sensors[k], w.pose(robot), p.cos_half_aperture);
    float d = wall_distance(fov, p.arena_radius_mm, range);
    for (std::uint32_t j = 0; j < w.robots(); ++j) {
      if (j != robot) {
        d = std::min(d, body_distance(fov, w.pose(j).position_mm, p.body_radius_mm, range));
      }
    }
    const float raw = p.table.raw_at(d) * w.sensor_gain(robot);
    if (raw != 0.0f) {
      const float noisy = raw + p.table.noise_at(d) * raw * p.sensor_noise_scale * z[k];
      out[k] = static_cast<std::uint16_t>(std::lround(std::clamp(noisy, 0.0f, 4095.0f)));
    }
  }
  return out;
}

// Compares every robot's readings; returns how many sensors read something (so that a test can
// check it looked at anything).
int expect_reference_readings(const WorldPhysics& w, std::uint64_t seed, const char* what) {
  int seen = 0;
  for (std::uint32_t i = 0; i < w.robots(); ++i) {
    const ProximityReadings expected = reference_sense(w, seed, i);
    EXPECT_EQ(w.sense(i), expected) << what << ": robot " << i << " at tick " << w.tick();
    seen += static_cast<int>(
        std::count_if(expected.begin(), expected.end(), [](std::uint16_t v) { return v != 0; }));
  }
  return seen;
}

WorldParams params(float arena_mm, float aperture_deg = 60.0f, float body_radius_mm = 35.0f) {
  proto::WorldConfig c;
  c.set_arena_diameter_mm(arena_mm);
  c.set_sensor_aperture_deg(aperture_deg);
  c.set_body_radius_mm(body_radius_mm);
  c.set_axle_mm(std::min(53.0f, 2.0f * body_radius_mm));
  return make_world_params(c);
}

Vec2 polar(double r, double a) {
  return {static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a))};
}

Vec2 heading(double a) {
  return polar(1.0, a);
}

// A layout of `n` bodies built to be awkward, from `rng`: each body either on the wall, touching
// an earlier one (at exactly two radii, or a hair more), or anywhere; all headings random. Bodies
// that would overlap are tried again.
std::vector<Pose> awkward_layout(const WorldParams& p, std::uint32_t n, Rng& rng) {
  const double r = p.body_radius_mm;
  const double wall = p.arena_radius_mm - r;
  std::vector<Pose> poses;
  while (poses.size() < n) {
    const double a = 2.0 * std::numbers::pi * rng.uniform01_double();
    Vec2 at;
    const double kind = rng.uniform01_double();
    if (kind < 0.3) {
      at = polar(wall * (1.0 - 1e-7 * rng.below(4)), a); // on the wall, or a few float steps in
    } else if (kind < 0.8 && !poses.empty()) {
      const Vec2 other = poses[rng.below(poses.size())].position_mm;
      const double gap = rng.below(3) == 0 ? 0.0 : 1e-3 * rng.below(100);
      at = other + polar(2.0 * r + gap, a);
    } else {
      at = polar(wall * std::sqrt(rng.uniform01_double()), a);
    }
    bool fits = norm2(at) <= static_cast<float>(wall * wall);
    for (const Pose& q : poses) {
      fits = fits && !(norm2(q.position_mm - at) < static_cast<float>(4.0 * r * r));
    }
    if (fits) {
      poses.push_back({at, heading(2.0 * std::numbers::pi * rng.uniform01_double())});
    }
  }
  return poses;
}

TEST(WorldSenseReference, AwkwardLayoutsReadAsTheAllPairsReference) {
  struct Case {
    float arena_mm;
    std::uint32_t robots;
    float aperture_deg;
    float body_radius_mm;
  };
  // The default arena; one narrower than a sensor's reach; a large one; wide and narrow views;
  // small bodies, dozens of them within a sensor's reach of each (more than sense() measures at
  // once).
  const Case cases[] = {{600.0f, 20, 60.0f, 35.0f},   {190.0f, 1, 60.0f, 35.0f},
                        {300.0f, 4, 60.0f, 35.0f},    {3000.0f, 300, 60.0f, 35.0f},
                        {1000.0f, 60, 170.0f, 35.0f}, {1000.0f, 60, 5.0f, 35.0f},
                        {300.0f, 150, 60.0f, 5.0f}};
  int seen = 0;
  for (const Case& c : cases) {
    const WorldParams p = params(c.arena_mm, c.aperture_deg, c.body_radius_mm);
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      WorldPhysics w(p, c.robots, seed);
      Rng rng(seed * 7919);
      w.set_poses(awkward_layout(p, c.robots, rng));
      seen += expect_reference_readings(w, seed, "awkward layout");
    }
  }
  EXPECT_GT(seen, 1000);
}

TEST(WorldSenseReference, CrowdedDrivenRunsReadAsTheAllPairsReference) {
  // Dense worlds driven hard, so that the physics leaves bodies pressed against the wall and each
  // other (at the contact skin), tick after tick.
  const std::uint64_t seed = 17;
  for (const float arena : {600.0f, 800.0f}) {
    const WorldParams p = params(arena);
    const auto n = static_cast<std::uint32_t>(arena == 600.0f ? 22 : 40);
    WorldPhysics w(p, n, seed);
    Rng pick(5);
    std::vector<WheelSpeeds> commands(n);
    int seen = 0;
    for (int t = 0; t < 300; ++t) {
      if (t % 30 == 0) {
        for (auto& cmd : commands) {
          cmd = {static_cast<int>(pick.below(2001)) - 1000,
                 static_cast<int>(pick.below(2001)) - 1000};
        }
      }
      w.step(commands);
      seen += expect_reference_readings(w, seed, "driven run");
      if (::testing::Test::HasFailure()) {
        return;
      }
    }
    EXPECT_GT(seen, 1000);
  }
}

} // namespace
} // namespace adea::sim
