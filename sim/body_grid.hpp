#pragma once
// A uniform grid of body ids over the arena's bounding square, so that contact, sensing and
// neighbour queries visit only the cells within reach instead of every body (the world must
// scale to 10 000 robots). Positions outside the square fall in its border cells.
//
// Each cell is a list threaded through one array per body (its first body, each body's next), so
// that rebuilding it every tick writes two arrays and allocates nothing, and a query walks a few
// contiguous heads. The order in which for_each_near() visits bodies is part of the world's
// results (contact resolution is sequential): cells row by row, a cell's bodies by ascending id.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "sim/kinematics.hpp"
#include "sim/vec2.hpp"

namespace adea::sim {

class BodyGrid {
public:
  // Cells of `cell_mm` covering [-half_extent_mm, half_extent_mm]^2, for bodies 0..bodies-1; empty.
  void reset(float half_extent_mm, float cell_mm, std::uint32_t bodies);
  void clear();
  // Files body `id` at `p` first in its cell (for placing bodies one by one, where the order does
  // not matter; rebuild() restores it).
  void insert(std::uint32_t id, Vec2 p);
  // Files every body of `poses` (one per id, at most `bodies`), each cell by ascending id.
  void rebuild(const std::vector<Pose>& poses);

  std::size_t cells() const { return head_.size(); }
  // The cell body `id` is filed in.
  std::size_t cell_of(std::uint32_t id) const { return cell_[id]; }

  // Calls f(id) for every body in the cells overlapping the square of half side `radius` round
  // `p`: a superset of the bodies within `radius`, which the caller culls by squared distance.
  template <class F> void for_each_near(Vec2 p, float radius, F&& f) const {
    any_near(p, radius, [&](std::uint32_t id) {
      f(id);
      return false;
    });
  }
  // Whether pred(id) holds for some body for_each_near() would visit, in its order, stopping at
  // the first.
  template <class P> bool any_near(Vec2 p, float radius, P&& pred) const {
    return any_cell_near(p, radius, [&](std::size_t cell) {
      for (std::int32_t id = head_[cell]; id != kEnd; id = next_[static_cast<std::size_t>(id)]) {
        if (pred(static_cast<std::uint32_t>(id))) {
          return true;
        }
      }
      return false;
    });
  }
  // Whether pred(cell) holds for some cell overlapping the square of half side `radius` round
  // `p`, row by row, stopping at the first.
  template <class P> bool any_cell_near(Vec2 p, float radius, P&& pred) const {
    const int x0 = coord(p.x - radius), x1 = coord(p.x + radius);
    const int y0 = coord(p.y - radius), y1 = coord(p.y + radius);
    for (int y = y0; y <= y1; ++y) {
      const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(side_);
      for (int x = x0; x <= x1; ++x) {
        if (pred(row + static_cast<std::size_t>(x))) {
          return true;
        }
      }
    }
    return false;
  }

private:
  static constexpr std::int32_t kEnd = -1;
  int coord(float v) const {
    // Clamped in float first, so that a body pushed outside the square (or a huge query radius)
    // lands in a border cell without overflowing the integer conversion.
    return static_cast<int>(
        std::clamp((v - origin_) * inv_cell_, 0.0f, static_cast<float>(side_ - 1)));
  }
  std::size_t cell_at(Vec2 p) const {
    return static_cast<std::size_t>(coord(p.y)) * static_cast<std::size_t>(side_) +
           static_cast<std::size_t>(coord(p.x));
  }
  float origin_ = 0.0f;
  float inv_cell_ = 1.0f;
  int side_ = 1;
  std::vector<std::int32_t> head_{kEnd}; // per cell: its first body, or kEnd
  std::vector<std::int32_t> next_;       // per body: the next body in its cell, or kEnd
  std::vector<std::uint32_t> cell_;      // per body: its cell
};

} // namespace adea::sim
