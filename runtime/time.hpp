#pragma once
// Time on the runtime's clock. Both clocks count from the runtime's start, so actor code reads
// the same numbers under the virtual clock (discrete-event time) and the real one (wall time).
#include <chrono>
#include <cmath>

namespace adea::runtime {

using Duration = std::chrono::nanoseconds;
// An instant on the runtime's clock, as the time elapsed since the runtime started.
using Time = std::chrono::nanoseconds;

// Seconds as a double, the unit of the protos and the results; and back, to the nearest
// nanosecond, so that a cost such as 1/150 s is not always rounded down.
inline double to_seconds(Duration d) {
  return std::chrono::duration<double>(d).count();
}
inline Duration from_seconds(double s) {
  return Duration(static_cast<Duration::rep>(std::llround(s * 1e9)));
}

} // namespace adea::runtime
