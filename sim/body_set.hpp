#pragma once
// A set of body ids that remembers its members in order of insertion: membership in one load,
// clearing in as many stores as it has members, so that a step touching few bodies of a large
// world costs nothing per body of it.
#include <cstdint>
#include <vector>

namespace adea::sim {

class BodySet {
public:
  // Empty, for bodies 0..bodies-1.
  void reset(std::uint32_t bodies) {
    in_.assign(bodies, 0);
    ids_.clear();
  }
  bool contains(std::uint32_t id) const { return in_[id] != 0; }
  // Adds `id`; whether it was new.
  bool insert(std::uint32_t id) {
    if (in_[id] != 0) {
      return false;
    }
    in_[id] = 1;
    ids_.push_back(id);
    return true;
  }
  void clear() {
    for (const std::uint32_t id : ids_) {
      in_[id] = 0;
    }
    ids_.clear();
  }
  bool empty() const { return ids_.empty(); }
  // The members, in order of insertion.
  const std::vector<std::uint32_t>& ids() const { return ids_; }

private:
  std::vector<std::uint8_t> in_;
  std::vector<std::uint32_t> ids_;
};

} // namespace adea::sim
