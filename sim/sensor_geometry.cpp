#include "sim/sensor_geometry.hpp"

#include <cmath>

namespace adea::sim {

FieldOfView place_sensor(const SensorGeometry& sensor, const Pose& body, float cos_half_aperture) {
  return {body.position_mm + rotate(sensor.position_mm, body.heading),
          rotate(sensor.axis, body.heading), rotate(sensor.left_edge, body.heading),
          rotate(sensor.right_edge, body.heading), cos_half_aperture};
}

namespace {

// The direction `to` if it lies in the field of view, else the edge of the view nearer to it.
// For a convex target seen from outside, the nearest visible point lies along this direction.
Vec2 clamp_into_view(const FieldOfView& fov, Vec2 to, float to_length, bool& inside) {
  inside = dot(to, fov.axis) >= to_length * fov.cos_half_aperture;
  return cross(fov.axis, to) >= 0.0f ? fov.left_edge : fov.right_edge;
}

} // namespace

float wall_distance(const FieldOfView& fov, float radius, float range) {
  const float r2 = norm2(fov.origin);
  const float inner = radius - range;
  if (inner > 0.0f && r2 < inner * inner) {
    return kNothingSeen; // even the nearest wall point is out of range
  }
  const float r = std::sqrt(r2);
  if (r >= radius) {
    return 0.0f;
  }
  // The nearest wall point lies straight outward from the arena's centre.
  bool inside = true;
  Vec2 dir = fov.axis;
  if (r > 0.0f) {
    const Vec2 outward = (1.0f / r) * fov.origin;
    dir = clamp_into_view(fov, outward, 1.0f, inside);
    if (inside) {
      const float d = radius - r;
      return d <= range ? d : kNothingSeen;
    }
  }
  // Along `dir` from inside the circle: |o + t dir| = radius, the positive root.
  const float b = dot(fov.origin, dir);
  const float t = -b + std::sqrt(b * b - (r2 - radius * radius));
  return t <= range ? t : kNothingSeen;
}

float body_distance(const FieldOfView& fov, Vec2 centre, float radius, float range) {
  const Vec2 to = centre - fov.origin;
  const float d2 = norm2(to);
  const float reach = range + radius;
  if (d2 > reach * reach) {
    return kNothingSeen;
  }
  const float d = std::sqrt(d2);
  if (d <= radius) {
    return 0.0f;
  }
  bool inside = false;
  const Vec2 edge = clamp_into_view(fov, to, d, inside);
  if (inside) {
    const float gap = d - radius;
    return gap <= range ? gap : kNothingSeen;
  }
  // Ray along the nearer edge against the disc.
  const float along = dot(to, edge);
  if (along <= 0.0f) {
    return kNothingSeen;
  }
  const float off2 = d2 - along * along;
  if (off2 > radius * radius) {
    return kNothingSeen;
  }
  const float t = along - std::sqrt(radius * radius - off2);
  return t <= range ? t : kNothingSeen;
}

void sense_distances(const Model& model, const Pose* bodies, int count, int self,
                     float out_mm[epuck::kControllerInputs]) {
  for (int k = 0; k < epuck::kControllerInputs; ++k) {
    out_mm[k] = kNothingSeen;
  }
  const Pose& me = bodies[self];
  const float range = model.sensor_table.range_mm();
  const float reach = model.sensor_reach_mm;

  const float wall_free = model.arena_radius_mm - reach;
  const bool near_wall = wall_free <= 0.0f || norm2(me.position_mm) >= wall_free * wall_free;
  int near[kMaxClones];
  int near_count = 0;
  const float body_reach = reach + model.body_radius_mm;
  for (int j = 0; j < count; ++j) {
    if (j != self && norm2(bodies[j].position_mm - me.position_mm) <= body_reach * body_reach) {
      near[near_count++] = j;
    }
  }
  if (!near_wall && near_count == 0) {
    return; // the common case: nothing within any sensor's reach
  }
  const float wall_inner = model.arena_radius_mm - range;
  for (int k = 0; k < epuck::kControllerInputs; ++k) {
    const SensorGeometry& sensor = model.sensors[k];
    // Place the sensor's apex first: most sensors of a body near the wall still face away from
    // it or are out of range, and the rest of the field of view costs three more rotations.
    const Vec2 origin = me.position_mm + rotate(sensor.position_mm, me.heading);
    const bool wall_in_reach =
        near_wall && (wall_inner <= 0.0f || norm2(origin) >= wall_inner * wall_inner);
    bool body_in_reach = false;
    for (int n = 0; n < near_count && !body_in_reach; ++n) {
      const float r = range + model.body_radius_mm;
      body_in_reach = norm2(bodies[near[n]].position_mm - origin) <= r * r;
    }
    if (!wall_in_reach && !body_in_reach) {
      continue;
    }
    const FieldOfView fov{origin, rotate(sensor.axis, me.heading),
                          rotate(sensor.left_edge, me.heading),
                          rotate(sensor.right_edge, me.heading), model.cos_half_aperture};
    float best = wall_in_reach ? wall_distance(fov, model.arena_radius_mm, range) : kNothingSeen;
    for (int n = 0; body_in_reach && n < near_count; ++n) {
      const float d = body_distance(fov, bodies[near[n]].position_mm, model.body_radius_mm, range);
      best = d < best ? d : best;
    }
    out_mm[k] = best;
  }
}

} // namespace adea::sim
