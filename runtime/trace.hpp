#pragma once
// The tracing hook: an observer outside the actors sees every send and receive, so the recorder
// of later issues needs no cooperation from the actors it records.
#include "runtime/time.hpp"

#include <cstdint>
#include <string_view>

namespace adea::runtime {

// Actor 0 is "outside": a message sent by code that is not an actor (a test, main()).
using ActorId = std::uint64_t;

struct TraceEvent {
  Time at;
  ActorId from;
  ActorId to;
  std::string_view from_name;
  std::string_view to_name;
  std::string_view type; // protobuf full name, or "<timer>", "<reply>", ... for runtime events
};

// Under the virtual clock every call comes from the single event-loop thread in a deterministic
// order. Under the real clock calls come from any worker thread at once: make it thread-safe.
class Tracer {
public:
  virtual ~Tracer() = default;
  virtual void on_send(const TraceEvent&) {}
  virtual void on_receive(const TraceEvent&) {}
  // Messages that will never be handled (overflow, stop, dead letters): reason says which.
  virtual void on_dropped(const TraceEvent&, std::string_view /*reason*/) {}
};

} // namespace adea::runtime
