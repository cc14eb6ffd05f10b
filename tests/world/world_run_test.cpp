// The reality side alone (world/world_run.hpp): every robot's fixed controller drives its body from
// t = 0, a run is as many robot-ticks as robots x ticks asked for, its world record covers every
// tick, ends with a final batch and holds as many pose samples as the ticks, and the same seed
// gives the same poses and the same record at 1 and 2 threads (another seed other poses).
#include "world/world_run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace adea::world {
namespace {

constexpr std::uint32_t kRobots = 24;
constexpr std::uint64_t kTicks = 200;

struct Recorded {
  FixedControllersRun run;
  std::vector<std::string> batches; // serialized, in order
  std::uint64_t samples = 0;        // pose samples, all robots
  bool final_last = false;          // the last batch, and only it, is final
};

Recorded run(std::uint64_t ticks, std::uint64_t seed, unsigned threads) {
  FixedControllersOptions o;
  o.config.mutable_world()->set_arena_diameter_mm(1200.0f);
  o.config.mutable_world()->set_poses_every(1);
  o.robots = kRobots;
  o.ticks = ticks;
  o.seed = seed;
  o.threads = threads;
  Recorded r;
  bool final_seen = false;
  o.on_record = [&](const proto::WorldRecordBatch& b) {
    EXPECT_FALSE(final_seen) << "a batch after the final one";
    final_seen = final_seen || b.final();
    r.batches.push_back(b.SerializeAsString());
    for (const auto& block : b.blocks()) {
      r.samples += block.samples();
    }
  };
  r.run = run_fixed_controllers(o);
  r.final_last = final_seen;
  return r;
}

float distance(const sim::Pose& a, const sim::Pose& b) {
  return std::hypot(a.position_mm.x - b.position_mm.x, a.position_mm.y - b.position_mm.y);
}

TEST(WorldRun, RunsRobotsTimesTicksAndRecordsEveryTick) {
  const Recorded r = run(kTicks, 1, 1);
  EXPECT_EQ(r.run.robot_ticks, kRobots * kTicks);
  EXPECT_NEAR(r.run.virtual_s, kTicks * 0.04, 1e-6);
  ASSERT_EQ(r.run.poses.size(), kRobots);
  EXPECT_TRUE(r.final_last);
  // The start poses (tick 0) and one sample per tick after, for every robot.
  EXPECT_EQ(r.samples, kRobots * (kTicks + 1));
}

TEST(WorldRun, EveryRobotDrivesItsController) {
  const Recorded start = run(0, 1, 1);
  const Recorded moved = run(kTicks, 1, 1);
  EXPECT_EQ(start.run.robot_ticks, 0u);
  ASSERT_EQ(start.run.poses.size(), kRobots);
  for (std::uint32_t i = 0; i < kRobots; ++i) {
    // The avoider drives forward at near full speed (about 130 mm/s) where nothing is in view:
    // 8 virtual seconds take every body well away from where it started.
    EXPECT_GT(distance(start.run.poses[i], moved.run.poses[i]), 50.0f) << "robot " << i;
  }
}

TEST(WorldRun, TheSameSeedGivesTheSamePosesAtOneAndTwoThreads) {
  const Recorded one = run(kTicks, 7, 1);
  const Recorded two = run(kTicks, 7, 2);
  ASSERT_EQ(one.run.poses.size(), two.run.poses.size());
  for (std::uint32_t i = 0; i < kRobots; ++i) {
    EXPECT_EQ(one.run.poses[i].position_mm.x, two.run.poses[i].position_mm.x) << "robot " << i;
    EXPECT_EQ(one.run.poses[i].position_mm.y, two.run.poses[i].position_mm.y) << "robot " << i;
    EXPECT_EQ(one.run.poses[i].heading.x, two.run.poses[i].heading.x) << "robot " << i;
    EXPECT_EQ(one.run.poses[i].heading.y, two.run.poses[i].heading.y) << "robot " << i;
  }
  EXPECT_EQ(one.batches, two.batches);
  EXPECT_EQ(one.run.receptions, two.run.receptions);
  const Recorded other = run(kTicks, 8, 1);
  EXPECT_NE(one.batches, other.batches);
}

} // namespace
} // namespace adea::world
