#pragma once
// The SPI exchange's two halves as plain values: what an in-process world hands its robots at
// every tick, without building a protobuf message per robot per tick (the design card keeps
// protobuf for the wire and for genes). Backends that speak protobuf convert at their edge.
#include <array>
#include <cstdint>

#include "adea/hal.pb.h"

namespace adea::hal {

// proto::MotorCommand: wheel speeds in motor steps per second.
struct MotorSpeeds {
  std::int32_t left_steps_s = 0;
  std::int32_t right_steps_s = 0;
  bool operator==(const MotorSpeeds&) const = default;
};

// proto::WorldTruth: what a world knows of one body, cumulative since it started.
struct Truth {
  std::uint64_t contacts = 0;
  std::uint64_t contact_ticks = 0;
  double distance_mm = 0.0;
  bool operator==(const Truth&) const = default;
};

// proto::SensorFrame. A frame from a peer may hold fewer readings than the e-puck's 8 (the
// controller reads 0 for a missing one) or more (ignored: no input sensor is beyond ps7).
struct Frame {
  static constexpr std::size_t kMaxReadings = 8;
  std::array<std::uint32_t, kMaxReadings> proximity{};
  std::uint32_t readings = 0; // how many of proximity[] the frame holds
  std::uint64_t sequence = 0;
  bool has_truth = false;
  Truth truth;
};

inline MotorSpeeds speeds_of(const proto::MotorCommand& c) {
  return {c.left_steps_s(), c.right_steps_s()};
}
inline proto::MotorCommand to_proto(const MotorSpeeds& s) {
  proto::MotorCommand c;
  c.set_left_steps_s(s.left_steps_s);
  c.set_right_steps_s(s.right_steps_s);
  return c;
}
inline Truth truth_of(const proto::WorldTruth& t) {
  return {t.contacts(), t.contact_ticks(), t.distance_mm()};
}
inline proto::WorldTruth to_proto(const Truth& t) {
  proto::WorldTruth w;
  w.set_contacts(t.contacts);
  w.set_contact_ticks(t.contact_ticks);
  w.set_distance_mm(t.distance_mm);
  return w;
}
Frame frame_of(const proto::SensorFrame& f);
proto::SensorFrame to_proto(const Frame& f);

} // namespace adea::hal
