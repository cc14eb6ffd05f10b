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

// Moves `pose` for `dt_s` seconds with left and right wheel speeds (mm/s) held constant: along a
// circular arc, or a straight line when they are equal.
void advance_pose(Pose& pose, float left_mm_s, float right_mm_s, float axle_mm, float dt_s);

} // namespace adea::sim
