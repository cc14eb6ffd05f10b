// The world's physics, sensing and IR medium pinned to the bit: long driven runs reduced to one
// digest of every pose, contact, reading, neighbour list and IR delivery, tick by tick. The
// digests were taken from the straightforward implementation (one grid query per sensor, a
// vector per grid cell) before the world was made fast, and taken again once when its Gaussian
// noise went to pairs from Marsaglia's polar method (Rng::normal_pair, commit 8d30782); any change to a
// result bit, to the order of random draws or to the order of contacts changes them. If a change of
// results is intended, take the new digests from the failure messages and say so in the commit.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "sim/ir_medium.hpp"
#include "sim/rng.hpp"
#include "sim/world_physics.hpp"

namespace adea::sim {
namespace {

// FNV-1a over the bytes of what a run produces.
class Digest {
public:
  void bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
      h_ = (h_ ^ p[i]) * 0x100000001b3ULL;
    }
  }
  template <class T> void value(const T& v) { bytes(&v, sizeof v); }
  void pose(const Pose& p) {
    value(p.position_mm.x);
    value(p.position_mm.y);
    value(p.heading.x);
    value(p.heading.y);
  }
  std::uint64_t get() const { return h_; }

private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

struct Scenario {
  float arena_mm;
  std::uint32_t robots;
  std::uint64_t seed;
  int ticks;
  float aperture_deg; // the sensors' opening angle
};

// Drives `s` with wheel speeds redrawn every 25 ticks (forward and back, turning hard), so that
// bodies meet, push, slide along the wall and each other; every robot sends a gene every third
// tick. The digest of every result of every tick, and counts that show what the run exercised.
struct RunDigest {
  std::uint64_t digest = 0;
  long body_contacts = 0, wall_contacts = 0, readings_seen = 0, deliveries = 0;
};

RunDigest run_digest(const Scenario& s) {
  proto::WorldConfig c;
  c.set_arena_diameter_mm(s.arena_mm);
  c.set_sensor_aperture_deg(s.aperture_deg);
  const WorldParams params = make_world_params(c);
  WorldPhysics world(params, s.robots, s.seed);
  IrMedium medium(params, s.seed, s.robots);
  Rng pick(s.seed ^ 0x5eed);
  std::vector<WheelSpeeds> commands(s.robots);
  std::vector<std::uint32_t> near;
  std::vector<IrDelivery> heard;
  proto::GenePacket gene;
  Digest d;
  RunDigest r;
  for (int t = 0; t < s.ticks; ++t) {
    if (t % 25 == 0) {
      for (auto& cmd : commands) {
        cmd = {static_cast<int>(pick.below(2401)) - 1200,
               static_cast<int>(pick.below(2401)) - 1200};
      }
    }
    world.step(commands);
    for (std::uint32_t i = 0; i < s.robots; ++i) {
      d.pose(world.pose(i));
    }
    for (const Contact& contact : world.contacts()) {
      d.value(contact.robot);
      d.value(contact.other);
      ++(contact.other == kWallContact ? r.wall_contacts : r.body_contacts);
    }
    for (std::uint32_t i = 0; i < s.robots; ++i) {
      const auto raw = world.sense(i);
      d.value(raw);
      r.readings_seen += std::count_if(raw.begin(), raw.end(), [](auto v) { return v != 0; });
      world.neighbours(i, params.ir_range_mm, near);
      // As 8 bytes on any target: armel's size_t has 4.
      d.value(static_cast<std::uint64_t>(near.size()));
      d.bytes(near.data(), near.size() * sizeof near[0]);
    }
    const double now = static_cast<double>(t + 1) * params.tick_s;
    for (std::uint32_t i = static_cast<std::uint32_t>(t % 3); i < s.robots; i += 3) {
      gene.set_index(i % 40);
      gene.set_value(static_cast<float>(t));
      medium.transmitted(i, now - params.tick_s * (1.0 - (i % 97) / 97.0), gene);
    }
    heard.clear();
    medium.deliver(now, world, heard);
    for (const IrDelivery& h : heard) {
      d.value(h.receiver);
      d.value(h.packet.sender());
      d.value(h.packet.index());
      d.value(h.packet.value());
    }
    r.deliveries += static_cast<long>(heard.size());
  }
  r.digest = d.get();
  return r;
}

struct Pinned {
  Scenario scenario;
  std::uint64_t digest;
};

TEST(WorldDigest, LongRunsGiveThePinnedBits) {
  const Pinned pinned[] = {
      // The default arena, crowded: bodies in contact with the wall and each other all the time.
      {{600.0f, 20, 1, 1500, 60.0f}, 0x7a76d064646f78b7ULL},
      // A dense small arena of 40.
      {{800.0f, 40, 7, 600, 60.0f}, 0x2a69ab879a238071ULL},
      // The swarm's 128 robots in 2.4 m (bench_sim's BM_WorldTick).
      {{2400.0f, 128, 3, 400, 60.0f}, 0x6214507f7bc8e6edULL},
      // 2000 robots in 6 m: many grid cells, and several bodies per cell.
      {{6000.0f, 2000, 5, 60, 60.0f}, 0xc8becfe40a0e1c66ULL},
      // An arena narrower than a sensor's reach (its wall in range of every point), few bodies.
      {{300.0f, 3, 9, 800, 60.0f}, 0xae3e30c1ec916461ULL},
      // Wide and narrow fields of view.
      {{1000.0f, 50, 11, 400, 170.0f}, 0x3eaa55deedf16631ULL},
      {{1000.0f, 50, 13, 400, 10.0f}, 0xcd2b78b3cc5047ffULL},
  };
  for (const Pinned& p : pinned) {
    const Scenario& s = p.scenario;
    const RunDigest r = run_digest(s);
    EXPECT_EQ(r.digest, p.digest) << std::hex << std::showbase << "digest " << r.digest << " for "
                                  << std::dec << s.robots << " robots in " << s.arena_mm
                                  << " mm, seed " << s.seed << ", aperture " << s.aperture_deg;
    // Each run did exercise contacts, sensing and the medium.
    EXPECT_GT(r.body_contacts, 10) << s.robots << " robots in " << s.arena_mm << " mm";
    EXPECT_GT(r.wall_contacts, 10) << s.robots << " robots in " << s.arena_mm << " mm";
    EXPECT_GT(r.readings_seen, 100) << s.robots << " robots in " << s.arena_mm << " mm";
    EXPECT_GT(r.deliveries, 0) << s.robots << " robots in " << s.arena_mm << " mm";
  }
}

} // namespace
} // namespace adea::sim
