#include "sim/body_grid.hpp"

#include <algorithm>
#include <cmath>

namespace adea::sim {

void BodyGrid::reset(float half_extent_mm, float cell_mm, std::uint32_t bodies) {
  origin_ = -half_extent_mm;
  inv_cell_ = 1.0f / cell_mm;
  side_ = std::max(1, static_cast<int>(std::ceil(2.0f * half_extent_mm / cell_mm)));
  head_.assign(static_cast<std::size_t>(side_) * static_cast<std::size_t>(side_), kEnd);
  next_.assign(bodies, kEnd);
  cell_.assign(bodies, 0);
}

void BodyGrid::clear() {
  // Only the cells bodies were filed in (a body never filed names cell 0, empty or not): a large
  // arena's cells outnumber its bodies, and rebuilding runs several times a tick.
  for (const std::uint32_t cell : cell_) {
    head_[cell] = kEnd;
  }
}

void BodyGrid::insert(std::uint32_t id, Vec2 p) {
  const std::size_t cell = cell_at(p);
  std::int32_t& head = head_[cell];
  cell_[id] = static_cast<std::uint32_t>(cell);
  next_[id] = head;
  head = static_cast<std::int32_t>(id);
}

void BodyGrid::rebuild(const std::vector<Pose>& poses) {
  clear();
  // Each body goes first in its cell, so in descending order each cell ends up ascending.
  for (std::size_t i = poses.size(); i-- > 0;) {
    insert(static_cast<std::uint32_t>(i), poses[i].position_mm);
  }
}

} // namespace adea::sim
