#pragma once
// The one error type for bad user input to the model: it names the field and the value.
#include <cmath>
#include <stdexcept>
#include <string>

namespace adea::sim {

class ConfigError : public std::runtime_error {
public:
  ConfigError(std::string field, const std::string& message)
      : std::runtime_error(field + ": " + message), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

private:
  std::string field_;
};

// A number as a user wrote it: no trailing zeros ("0.04", not "0.040000").
inline std::string format_number(double v) {
  std::string s = std::to_string(v);
  s.erase(s.find_last_not_of('0') + 1);
  if (!s.empty() && s.back() == '.') {
    s.pop_back();
  }
  return s;
}

// Throws ConfigError(field) unless lo < value <= hi (open below) or lo <= value <= hi (closed);
// finite in any case. Shared by every make_*() that validates a configuration message.
inline void check_range(const std::string& field, double value, double lo, double hi,
                        bool open_below) {
  const bool ok = std::isfinite(value) && (open_below ? value > lo : value >= lo) && value <= hi;
  if (!ok) {
    throw ConfigError(field, "must lie in " + std::string(open_below ? "(" : "[") +
                                 format_number(lo) + ", " + format_number(hi) + "], is " +
                                 format_number(value));
  }
}

} // namespace adea::sim
