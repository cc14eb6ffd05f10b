#pragma once
// A plain 2-D vector of floats (millimetres in the simulator). Value type, free functions, no
// hidden state: the maths of a step reads top to bottom.

namespace adea::sim {

struct Vec2 {
  float x = 0.0f;
  float y = 0.0f;
};

constexpr Vec2 operator+(Vec2 a, Vec2 b) {
  return {a.x + b.x, a.y + b.y};
}
constexpr Vec2 operator-(Vec2 a, Vec2 b) {
  return {a.x - b.x, a.y - b.y};
}
constexpr Vec2 operator*(float k, Vec2 a) {
  return {k * a.x, k * a.y};
}
constexpr float dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.y * b.y;
}
// z of the 3-D cross product: > 0 when b lies counter-clockwise (to the left) of a.
constexpr float cross(Vec2 a, Vec2 b) {
  return a.x * b.y - a.y * b.x;
}
constexpr float norm2(Vec2 a) {
  return dot(a, a);
}

// Rotates body-frame vector v into the world frame of a body whose heading is the unit vector h.
constexpr Vec2 rotate(Vec2 v, Vec2 h) {
  return {h.x * v.x - h.y * v.y, h.y * v.x + h.x * v.y};
}

} // namespace adea::sim
