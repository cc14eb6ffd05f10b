#pragma once
// Differential-drive kinematics with exact arc integration over one step (Dudek and Jenkin's
// two-wheel equations, as the paper cites). The heading is kept as a unit vector, so the step
// needs no trigonometric library call for the turn angles an e-puck can reach in 40 ms.
#include "sim/vec2.hpp"

namespace adea::sim {

struct Pose {
  Vec2 position_mm;
  Vec2 heading{1.0f, 0.0f}; // unit vector
};

// Below this turn angle per step (radians) the Taylor series of arc_series() are exact to float
// precision (the first dropped terms are < 2e-11). An e-puck turns at most 2 x 128 / 53 x 0.04 =
// 0.19 rad; advance_pose() uses std::cos and std::sin at or beyond it.
inline constexpr float kArcSeriesLimit = 0.25f;

template <class T> struct ArcTerms {
  T cos_phi, sin_phi; // rotation over the step
  T sinc;             // sin(phi) / phi
  T versinc;          // (1 - cos(phi)) / phi
};

// The arc's terms for a turn of `phi` below kArcSeriesLimit, by their Taylor series. A template
// so that the batched evaluator runs the same expressions on SIMD lanes (T a vector of floats),
// and so the same roundings.
template <class T> ArcTerms<T> arc_series(T phi) {
  const T p2 = phi * phi;
  const T sinc = 1.0f - p2 * (1.0f / 6 - p2 * (1.0f / 120 - p2 * (1.0f / 5040)));
  // (1 - cos phi) / phi^2, which gives both cos phi and versinc.
  const T versine_ratio = 1.0f / 2 - p2 * (1.0f / 24 - p2 * (1.0f / 720 - p2 * (1.0f / 40320)));
  return {1.0f - p2 * versine_ratio, phi * sinc, sinc, phi * versine_ratio};
}

// Moves `pose` for `dt_s` seconds with left and right wheel speeds (mm/s) held constant: along a
// circular arc, or a straight line when they are equal.
void advance_pose(Pose& pose, float left_mm_s, float right_mm_s, float axle_mm, float dt_s);

} // namespace adea::sim
