#include "sim/kinematics.hpp"

#include <cmath>

namespace adea::sim {

namespace {

// Below this turn angle per step (radians) the Taylor series below are exact to float precision
// (the first dropped terms are < 2e-11). An e-puck turns at most 2 x 128 / 53 x 0.04 = 0.19 rad.
constexpr float kSeriesLimit = 0.25f;

struct ArcTerms {
  float cos_phi, sin_phi; // rotation over the step
  float sinc;             // sin(phi) / phi
  float versinc;          // (1 - cos(phi)) / phi
};

ArcTerms arc_terms(float phi) {
  if (std::fabs(phi) < kSeriesLimit) {
    const float p2 = phi * phi;
    return {1.0f - p2 * (1.0f / 2 - p2 * (1.0f / 24 - p2 * (1.0f / 720 - p2 * (1.0f / 40320)))),
            phi * (1.0f - p2 * (1.0f / 6 - p2 * (1.0f / 120 - p2 * (1.0f / 5040)))),
            1.0f - p2 * (1.0f / 6 - p2 * (1.0f / 120 - p2 * (1.0f / 5040))),
            phi * (1.0f / 2 - p2 * (1.0f / 24 - p2 * (1.0f / 720 - p2 * (1.0f / 40320))))};
  }
  const float c = std::cos(phi);
  const float s = std::sin(phi);
  return {c, s, s / phi, (1.0f - c) / phi};
}

} // namespace

void advance_pose(Pose& pose, float left_mm_s, float right_mm_s, float axle_mm, float dt_s) {
  const float forward_mm = 0.5f * (left_mm_s + right_mm_s) * dt_s;
  const float phi = (right_mm_s - left_mm_s) / axle_mm * dt_s;
  const ArcTerms t = arc_terms(phi);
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
