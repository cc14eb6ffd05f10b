#pragma once
// The world's sensing of one body: its eight proximity sensors at once, one sensor per SIMD lane
// (sim/simd_lanes.hpp), by the very distances of sim/sensor_geometry.hpp, which give a lane the
// bits the scalar code gives its sensor. The world finds what is near; this measures it.
#include <array>
#include <span>

#include "sim/kinematics.hpp"
#include "sim/model.hpp"
#include "sim/sensor_geometry.hpp"
#include "sim/sensor_table.hpp"
#include "sim/vec2.hpp"

namespace adea::sim {

// Eight sensors' geometry by column (sensor k in element k), as the lanes load it.
struct SensorRingColumns {
  SensorRingColumns(const std::array<SensorGeometry, 8>& sensors, float cos_half_aperture);
  std::array<float, 8> position_x, position_y, axis_x, axis_y, left_x, left_y, right_x, right_y;
  float cos_half_aperture;
};

// Folds into distance_mm[k] what sensor k of `body` sees of the wall (if `wall` is given: in the
// first call only, which takes it as the nearest so far) and of the bodies of radius `bodies`
// centred at `others`, each as std::min(nearest so far, d) keeps it, so that one body's sensing
// may come in several calls. kNothingSeen where nothing is seen. Pure: it reads its arguments and
// writes distance_mm.
void ring_distances(const SensorRingColumns& ring, const Pose& body, const SensedCircle* wall,
                    const SensedCircle& bodies, std::span<const Vec2> others,
                    std::array<float, 8>& distance_mm);

// table.raw_at(distance_mm[k]) for the eight sensors at once (SensorTable::raw_at lane by lane).
std::array<float, 8> ring_raw(const SensorTable& table, const std::array<float, 8>& distance_mm);

} // namespace adea::sim
