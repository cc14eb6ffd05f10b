#pragma once
// Random start poses, shared by the embedded evaluation's clones and the world's bodies: the
// same draws in the same order, so that both keep their streams.
#include <cmath>
#include <numbers>

#include "sim/rng.hpp"
#include "sim/vec2.hpp"

namespace adea::sim {

// A point uniform over the disc of `radius` about the origin (the square root of a uniform
// radius fraction is uniform over the area). Two draws: radius, then angle.
inline Vec2 uniform_in_disc(Rng& rng, float radius) {
  const float r = radius * std::sqrt(rng.uniform01());
  const double a = 2.0 * std::numbers::pi * rng.uniform01_double();
  return {r * static_cast<float>(std::cos(a)), r * static_cast<float>(std::sin(a))};
}

// A unit heading, uniform in angle. One draw.
inline Vec2 uniform_heading(Rng& rng) {
  const double h = 2.0 * std::numbers::pi * rng.uniform01_double();
  return {static_cast<float>(std::cos(h)), static_cast<float>(std::sin(h))};
}

} // namespace adea::sim
