// Length-delimited framing of the TCP protocol: split reads, oversized and malformed input.
#include <gtest/gtest.h>

#include "adea/wire.pb.h"
#include "hal/tcp_backend.hpp"
#include "hal/wire_codec.hpp"

namespace wire = adea::hal::wire;
using adea::proto::RobotToWorld;

TEST(WireCodec, MessagesSurviveByteByByteDelivery) {
  RobotToWorld a, b;
  a.mutable_hello()->set_robot_id(3);
  a.mutable_hello()->set_protocol_version(1);
  b.mutable_motor()->set_left_steps_s(-200);
  std::string bytes;
  wire::append_delimited(a, bytes);
  wire::append_delimited(b, bytes);
  wire::Decoder d;
  std::vector<RobotToWorld> got;
  for (char c : bytes) {
    d.feed(&c, 1);
    RobotToWorld m;
    while (d.next(m) == wire::Decoder::Status::message) {
      got.push_back(m);
    }
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].hello().robot_id(), 3u);
  EXPECT_EQ(got[1].motor().left_steps_s(), -200);
}

TEST(WireCodec, AnOversizedLengthIsRefusedBeforeItsBytesArrive) {
  wire::Decoder d;
  const unsigned char prefix[] = {0x81, 0x80, 0x04}; // 65537
  d.feed(reinterpret_cast<const char*>(prefix), sizeof prefix);
  RobotToWorld m;
  EXPECT_EQ(d.next(m), wire::Decoder::Status::error);
  EXPECT_NE(d.error().find("over 65536"), std::string::npos) << d.error();
}

TEST(WireCodec, GarbageIsAnError) {
  wire::Decoder d;
  const unsigned char junk[] = {0x05, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};
  d.feed(reinterpret_cast<const char*>(junk), sizeof junk);
  RobotToWorld m;
  EXPECT_EQ(d.next(m), wire::Decoder::Status::error);
  wire::Decoder e;
  const unsigned char endless[] = {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};
  e.feed(reinterpret_cast<const char*>(endless), sizeof endless);
  EXPECT_EQ(e.next(m), wire::Decoder::Status::error);
}

TEST(WireCodec, HostPortIsParsedWithErrorsNamingTheText) {
  EXPECT_EQ(adea::hal::parse_host_port("127.0.0.1:7000").second, 7000);
  EXPECT_THROW(adea::hal::parse_host_port("127.0.0.1"), std::invalid_argument);
  EXPECT_THROW(adea::hal::parse_host_port("h:99999"), std::invalid_argument);
  EXPECT_THROW(adea::hal::parse_host_port("h:12x"), std::invalid_argument);
}
