#include "apps/cli/config_loader.hpp"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <cstring>
#include <fstream>
#include <sstream>

#include "sim/config_error.hpp"
#include "sim/sensor_table.hpp"

namespace adea::cli {

namespace {

class CollectErrors : public google::protobuf::io::ErrorCollector {
public:
  void AddError(int line, google::protobuf::io::ColumnNumber column,
                const std::string& message) override {
    if (first_.empty()) {
      first_ = std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " + message;
    }
  }
  const std::string& first() const { return first_; }

private:
  std::string first_;
};

// "sim.evaluation_steps=500" -> "sim { evaluation_steps: 500 }".
std::string override_to_text(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw sim::ConfigError("--set", "expected path=value, got '" + assignment + "'");
  }
  std::vector<std::string> path;
  std::stringstream parts(assignment.substr(0, eq));
  for (std::string part; std::getline(parts, part, '.');) {
    path.push_back(part);
  }
  std::string text;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    text += path[i] + " { ";
  }
  text += path.back() + ": " + assignment.substr(eq + 1);
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    text += " }";
  }
  return text;
}

} // namespace

std::string read_file(const std::string& path, const std::string& field) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw sim::ConfigError(field, "cannot read '" + path + "': " + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void merge_text_format(const std::string& text, const std::string& source,
                       google::protobuf::Message& message) {
  google::protobuf::TextFormat::Parser parser;
  CollectErrors errors;
  parser.RecordErrorsTo(&errors);
  if (!parser.MergeFromString(text, &message)) {
    throw sim::ConfigError(source, errors.first().empty() ? "not a valid text-format config"
                                                          : errors.first());
  }
}

void apply_override(const std::string& assignment, proto::Config& config) {
  merge_text_format(override_to_text(assignment), "--set " + assignment, config);
}

void load_sensor_table_csv(proto::Config& config) {
  if (config.sim().has_sensor_table_csv()) {
    const std::string& csv = config.sim().sensor_table_csv();
    const auto points = sim::parse_sensor_table_csv(read_file(csv, "sim.sensor_table_csv"), csv);
    auto* sim = config.mutable_sim();
    sim->clear_sensor_table();
    for (const auto& p : points) {
      auto* point = sim->add_sensor_table();
      point->set_distance_mm(p.distance_mm);
      point->set_raw(p.raw);
      point->set_noise(p.noise);
    }
  }
}

proto::Config load_config(const std::optional<std::string>& path,
                          const std::vector<std::string>& overrides) {
  proto::Config config;
  if (path) {
    merge_text_format(read_file(*path, "--config"), *path, config);
  }
  for (const auto& assignment : overrides) {
    apply_override(assignment, config);
  }
  load_sensor_table_csv(config);
  return config;
}

} // namespace adea::cli
