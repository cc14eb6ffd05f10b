#pragma once
// The one clock interface actors see. Two implementations: VirtualClock (discrete-event time,
// nothing sleeps) and RealClock (wall time, timers on Boost.Asio).
#include "runtime/time.hpp"

#include <cstdint>
#include <functional>

namespace adea::runtime {

using TimerHandle = std::uint64_t;

class Clock {
public:
  virtual ~Clock() = default;
  virtual Time now() const = 0;
  // Calls fire() at instant `at` (at once if it is past). Virtual: on the event-loop thread, in
  // (at, sequence) order. Real: on the timer thread. fire() must not block.
  virtual TimerHandle schedule(Time at, std::function<void()> fire) = 0;
  // A timer already fired or unknown is ignored.
  virtual void cancel(TimerHandle handle) = 0;
  // Timers scheduled and not yet fired or cancelled.
  virtual std::size_t pending_timers() const = 0;
  // Stops the clock's own threads, if it has any (the real clock's timer thread).
  virtual void shutdown() {}
};

} // namespace adea::runtime
