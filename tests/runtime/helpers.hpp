#pragma once
// Small helpers shared by the runtime tests.
#include "runtime/runtime.hpp"

#include <google/protobuf/wrappers.pb.h>

#include <mutex>
#include <sstream>
#include <string>
#include <vector>

namespace adea::runtime::testing {

using google::protobuf::Int64Value;
using google::protobuf::StringValue;
using namespace std::chrono_literals;

inline Int64Value i64(std::int64_t v) {
  Int64Value m;
  m.set_value(v);
  return m;
}

inline StringValue str(std::string s) {
  StringValue m;
  m.set_value(std::move(s));
  return m;
}

inline std::int64_t ms(Time t) {
  return std::chrono::duration_cast<std::chrono::milliseconds>(t).count();
}

// Records every send and receive as text, the way a recorder would.
class RecordingTracer : public Tracer {
public:
  void on_send(const TraceEvent& e) override { add("send", e); }
  void on_receive(const TraceEvent& e) override { add("recv", e); }
  void on_dropped(const TraceEvent& e, std::string_view reason) override {
    add("drop(" + std::string(reason) + ")", e);
  }
  std::vector<std::string> lines() const {
    std::lock_guard lock(mutex_);
    return lines_;
  }

private:
  void add(const std::string& what, const TraceEvent& e) {
    std::ostringstream s;
    s << e.at.count() << ' ' << what << ' ' << e.from_name << "->" << e.to_name << ' ' << e.type;
    std::lock_guard lock(mutex_);
    lines_.push_back(s.str());
  }
  mutable std::mutex mutex_;
  std::vector<std::string> lines_;
};

} // namespace adea::runtime::testing
