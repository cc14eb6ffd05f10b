#pragma once
// What an IR proximity sensor's triangular field of view sees: the distance from the sensor to
// the nearest point of the arena wall or of another body inside it. Pure geometry, no noise.
//
// The field of view is the isosceles triangle with its apex at the sensor, its axis along the
// sensor's heading, the given aperture, and as its length the calibration table's range. Readings
// depend on the straight-line distance to the nearest visible point; past the range the table
// reads nothing, so the triangle behaves as the sector of that radius.
#include <limits>

#include "sim/kinematics.hpp"
#include "sim/model.hpp"
#include "sim/vec2.hpp"

namespace adea::sim {

inline constexpr float kNothingSeen = std::numeric_limits<float>::infinity();

// A sensor placed in the world frame.
struct FieldOfView {
  Vec2 origin;
  Vec2 axis;
  Vec2 left_edge;
  Vec2 right_edge;
  float cos_half_aperture;
};

FieldOfView place_sensor(const SensorGeometry& sensor, const Pose& body, float cos_half_aperture);

// Distance to the inside of a circular wall of `radius` centred at the origin, or kNothingSeen
// when the nearest point in view is farther than `range`.
float wall_distance(const FieldOfView& fov, float radius, float range);

// Distance to the disc (`centre`, `radius`), or kNothingSeen when it is not in view within
// `range`. 0 if the sensor is inside the disc.
float body_distance(const FieldOfView& fov, Vec2 centre, float radius, float range);

// The distances seen by the model's six controller sensors of body `self` among `count` bodies
// (all of radius model.body_radius_mm) in the model's arena. Bodies out of reach are culled with
// squared distances before any sensor is placed.
void sense_distances(const Model& model, const Pose* bodies, int count, int self,
                     float out_mm[epuck::kControllerInputs]);

} // namespace adea::sim
