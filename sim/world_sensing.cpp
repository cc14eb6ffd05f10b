#include "sim/world_sensing.hpp"

#include <cstring>

#include "sim/simd_lanes.hpp"

namespace adea::sim {

namespace {

using L = SimdLanes<8>;
using F = L::F;

F load(const std::array<float, 8>& column) {
  F v;
  std::memcpy(&v, column.data(), sizeof v);
  return v;
}

BasicVec2<F> splat(Vec2 v) {
  return {L::splat(v.x), L::splat(v.y)};
}

// The eight fields of view of `body`: sensor_origin() and place_sensor() lane by lane (the
// heading in every lane, so that rotate() multiplies as it does for one sensor).
BasicFieldOfView<F> place_ring(const SensorRingColumns& ring, const Pose& body) {
  const BasicVec2<F> heading = splat(body.heading);
  const auto turned = [&](const std::array<float, 8>& x, const std::array<float, 8>& y) {
    return rotate(BasicVec2<F>{load(x), load(y)}, heading);
  };
  return {splat(body.position_mm) + turned(ring.position_x, ring.position_y),
          turned(ring.axis_x, ring.axis_y), turned(ring.left_x, ring.left_y),
          turned(ring.right_x, ring.right_y), ring.cos_half_aperture};
}

} // namespace

SensorRingColumns::SensorRingColumns(const std::array<SensorGeometry, 8>& sensors,
                                     float cos_half_aperture)
    : cos_half_aperture(cos_half_aperture) {
  for (std::size_t k = 0; k < sensors.size(); ++k) {
    position_x[k] = sensors[k].position_mm.x;
    position_y[k] = sensors[k].position_mm.y;
    axis_x[k] = sensors[k].axis.x;
    axis_y[k] = sensors[k].axis.y;
    left_x[k] = sensors[k].left_edge.x;
    left_y[k] = sensors[k].left_edge.y;
    right_x[k] = sensors[k].right_edge.x;
    right_y[k] = sensors[k].right_edge.y;
  }
}

void ring_distances(const SensorRingColumns& ring, const Pose& body, const SensedCircle* wall,
                    const SensedCircle& bodies, std::span<const Vec2> others,
                    std::array<float, 8>& distance_mm) {
  const BasicFieldOfView<F> fov = place_ring(ring, body);
  F nearest = load(distance_mm);
  // std::min(nearest, d), lane by lane: d where it is smaller, else what was there.
  const auto fold = [&](F d) { nearest = d < nearest ? d : nearest; };
  if (wall != nullptr) {
    nearest = wall_distance<L>(fov, *wall); // as the nearest so far: the wall comes first
  }
  for (const Vec2 centre : others) {
    fold(body_distance<L>(fov, splat(centre), bodies));
  }
  std::memcpy(distance_mm.data(), &nearest, sizeof nearest);
}

std::array<float, 8> ring_raw(const SensorTable& table, const std::array<float, 8>& distance_mm) {
  const F raw = table.raw_at<L>(load(distance_mm));
  std::array<float, 8> out;
  std::memcpy(out.data(), &raw, sizeof raw);
  return out;
}

} // namespace adea::sim
