#pragma once
// The one error type for bad user input to the model: it names the field and the value.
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

} // namespace adea::sim
