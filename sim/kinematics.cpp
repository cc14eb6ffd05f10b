#include "sim/kinematics.hpp"

#include <cmath>

namespace adea::sim {

namespace {

ArcTerms<float> arc_terms(float phi) {
  if (std::fabs(phi) < kArcSeriesLimit) {
    return arc_series(phi);
  }
  const float c = std::cos(phi);
  const float s = std::sin(phi);
  return {c, s, s / phi, (1.0f - c) / phi};
}

} // namespace

void advance_pose(Pose& pose, float left_mm_s, float right_mm_s, float axle_mm, float dt_s) {
  const float forward_mm = 0.5f * (left_mm_s + right_mm_s) * dt_s;
  const float phi = (right_mm_s - left_mm_s) / axle_mm * dt_s;
  const ArcTerms<float> t = arc_terms(phi);
  // Displacement in the body frame at the start of the step: (R sin phi, R (1 - cos phi)) with
  // R = forward / phi, written without the division so that phi = 0 needs no special case.
  const Vec2 local{forward_mm * t.sinc, forward_mm * t.versinc};
  pose.position_mm = pose.position_mm + rotate(local, pose.heading);
  Vec2 h = rotate({t.cos_phi, t.sin_phi}, pose.heading);
  // One Newton step back onto the unit circle keeps rounding from accumulating over 1500 steps.
  const float k = 1.5f - 0.5f * norm2(h);
  pose.heading = k * h;
}

} // namespace adea::sim
