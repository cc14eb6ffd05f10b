// The world server's handling of bad peers: each is closed with a logged reason while a good
// robot keeps being served; a robot that disconnects can reconnect with its id.
#include <gtest/gtest.h>

#include <mutex>
#include <thread>
#include <vector>

#include "raw_client.hpp"
#include "world/world_server.hpp"

using adea::proto::WorldToRobot;
using adea::test::RawClient;

namespace {

class WorldServerTest : public ::testing::Test {
protected:
  void SetUp() override {
    adea::world::WorldServerConfig c;
    adea::proto::WorldConfig w;
    w.set_ir_range_mm(10000); // every body hears every other
    w.set_ir_loss_probability(0);
    c.params = adea::sim::make_world_params(w);
    c.robots = 3;
    c.speed = 10; // 4 ms ticks: frames arrive quickly
    c.log = [this](const std::string& line) {
      std::lock_guard lock(mutex_);
      log_.push_back(line);
    };
    server_ = std::make_unique<adea::world::WorldServer>(c);
    thread_ = std::thread([this] { server_->run(); });
  }
  void TearDown() override {
    server_->stop();
    thread_.join();
  }
  bool logged(const std::string& text) {
    std::lock_guard lock(mutex_);
    for (const auto& l : log_) {
      if (l.find(text) != std::string::npos) {
        return true;
      }
    }
    return false;
  }
  // A robot that has been welcomed and gets frames.
  std::unique_ptr<RawClient> good_robot(std::uint32_t id) {
    auto c = std::make_unique<RawClient>(server_->port());
    EXPECT_TRUE(c->connected());
    c->hello(id);
    WorldToRobot m;
    EXPECT_TRUE(c->read(m));
    EXPECT_TRUE(m.has_welcome()) << m.DebugString();
    EXPECT_EQ(m.welcome().robots(), 3u);
    return c;
  }
  void expect_frames(RawClient& c) {
    for (int i = 0; i < 3; ++i) {
      WorldToRobot m;
      ASSERT_TRUE(c.read(m)) << "frame " << i;
      EXPECT_TRUE(m.has_frame());
      EXPECT_EQ(m.frame().proximity_size(), 8);
    }
  }
  std::string refusal(RawClient& c) {
    WorldToRobot m;
    if (!c.read(m) || !m.has_refused()) {
      return "(no refusal)";
    }
    EXPECT_TRUE(c.closed_by_server());
    return m.refused().reason();
  }

  std::unique_ptr<adea::world::WorldServer> server_;
  std::thread thread_;
  std::mutex mutex_;
  std::vector<std::string> log_;
};

} // namespace

TEST_F(WorldServerTest, GarbageClosesOnlyThatConnection) {
  auto good = good_robot(0);
  RawClient bad(server_->port());
  bad.send_bytes(std::string("\x05\xff\xff\xff\xff\xff", 6));
  EXPECT_TRUE(bad.closed_by_server());
  EXPECT_TRUE(logged("unparsable"));
  expect_frames(*good);
  EXPECT_EQ(server_->connected(), 1u);
}

TEST_F(WorldServerTest, OversizedMessagesAreRefused) {
  auto good = good_robot(1);
  RawClient bad(server_->port());
  bad.send_bytes(std::string("\xa0\x8d\x06", 3)); // varint 100000: over 64 KiB
  EXPECT_TRUE(bad.closed_by_server());
  EXPECT_TRUE(logged("over 65536 bytes"));
  expect_frames(*good);
}

TEST_F(WorldServerTest, DataBeforeTheHandshakeIsRefused) {
  auto good = good_robot(0);
  RawClient bad(server_->port());
  adea::proto::RobotToWorld motor;
  motor.mutable_motor()->set_left_steps_s(500);
  bad.send(motor);
  EXPECT_NE(refusal(bad).find("expected hello first"), std::string::npos);
  expect_frames(*good);
}

TEST_F(WorldServerTest, WrongVersionOutOfRangeIdAndDuplicateIdAreRefused) {
  auto good = good_robot(2);
  RawClient v(server_->port());
  v.hello(0, 99);
  EXPECT_NE(refusal(v).find("protocol_version 99"), std::string::npos);
  RawClient range(server_->port());
  range.hello(3);
  EXPECT_NE(refusal(range).find("robot_id 3 out of range 0..2"), std::string::npos);
  RawClient twin(server_->port());
  twin.hello(2);
  EXPECT_NE(refusal(twin).find("already connected"), std::string::npos);
  RawClient second(server_->port()); // a second hello after a good one is out of order
  second.hello(1);
  WorldToRobot m;
  ASSERT_TRUE(second.read(m));
  second.hello(1);
  EXPECT_NE(refusal(second).find("second hello"), std::string::npos);
  expect_frames(*good);
  EXPECT_GE(server_->closed_for_errors(), 4u);
}

TEST_F(WorldServerTest, ARobotThatLeavesCanComeBackWithItsId) {
  auto other = good_robot(1);
  {
    auto first = good_robot(0);
    expect_frames(*first);
  } // disconnects
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (server_->connected() != 1 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(server_->connected(), 1u);
  auto again = good_robot(0);
  expect_frames(*again);
  expect_frames(*other);
}

TEST_F(WorldServerTest, GenesTravelBetweenRobotsInRange) {
  auto a = good_robot(0);
  auto b = good_robot(1);
  adea::proto::RobotToWorld gene;
  gene.mutable_ir_send()->set_index(4);
  gene.mutable_ir_send()->set_value(0.25f);
  for (int i = 0; i < 20; ++i) {
    a->send(gene);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  WorldToRobot m;
  int heard = 0;
  while (heard == 0 && std::chrono::steady_clock::now() < deadline &&
         b->read(m, std::chrono::milliseconds(100))) {
    if (m.has_ir_received()) {
      ++heard;
      EXPECT_EQ(m.ir_received().sender(), 0u);
      EXPECT_EQ(m.ir_received().index(), 4u);
      EXPECT_FLOAT_EQ(m.ir_received().value(), 0.25f);
    }
  }
  EXPECT_GT(heard, 0);
}
