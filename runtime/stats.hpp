#pragma once
// Counters that make every loss visible: nothing is dropped or fails without a count here.
#include <cstdint>

namespace adea::runtime {

struct ActorStats {
  std::uint64_t handled = 0;
  std::uint64_t failures = 0;
  std::uint64_t restarts = 0;
  std::uint64_t dropped_overflow = 0; // evicted by drop_oldest
  std::uint64_t dropped_on_stop = 0;  // still queued when the actor stopped
  bool stopped = false;
};

struct RuntimeStats {
  std::uint64_t sent = 0;
  std::uint64_t handled = 0;
  std::uint64_t failures = 0;
  std::uint64_t restarts = 0;
  std::uint64_t dropped_overflow = 0;
  std::uint64_t dropped_on_stop = 0;
  std::uint64_t dead_letters = 0; // sent to an actor that had already stopped
  std::uint64_t late_replies = 0; // answers that arrived after their request timed out
};

} // namespace adea::runtime
