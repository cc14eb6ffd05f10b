#pragma once
// Time on the runtime's clock. Both clocks count from the runtime's start, so actor code reads
// the same numbers under the virtual clock (discrete-event time) and the real one (wall time).
#include <chrono>

namespace adea::runtime {

using Duration = std::chrono::nanoseconds;
// An instant on the runtime's clock, as the time elapsed since the runtime started.
using Time = std::chrono::nanoseconds;

} // namespace adea::runtime
