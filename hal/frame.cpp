#include "hal/frame.hpp"

#include <algorithm>

namespace adea::hal {

Frame frame_of(const proto::SensorFrame& f) {
  Frame out;
  out.readings = static_cast<std::uint32_t>(
      std::min<std::size_t>(static_cast<std::size_t>(f.proximity_size()), Frame::kMaxReadings));
  std::copy_n(f.proximity().begin(), out.readings, out.proximity.begin());
  out.sequence = f.sequence();
  out.has_truth = f.has_truth();
  if (out.has_truth) {
    out.truth = truth_of(f.truth());
  }
  return out;
}

proto::SensorFrame to_proto(const Frame& f) {
  proto::SensorFrame out;
  out.mutable_proximity()->Add(f.proximity.begin(), f.proximity.begin() + f.readings);
  out.set_sequence(f.sequence);
  if (f.has_truth) {
    *out.mutable_truth() = to_proto(f.truth);
  }
  return out;
}

} // namespace adea::hal
