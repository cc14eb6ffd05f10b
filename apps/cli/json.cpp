#include "apps/cli/json.hpp"

#include <google/protobuf/util/json_util.h>

#include <stdexcept>

namespace adea::cli {

std::string to_json(const google::protobuf::Message& report) {
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;    // `steps_run`, not `stepsRun`: the contract
  options.always_print_primitive_fields = true; // `aborted: false` is information too
  std::string out;
  const auto status = google::protobuf::util::MessageToJsonString(report, &out, options);
  if (!status.ok()) {
    throw std::runtime_error("cannot print JSON: " + status.ToString());
  }
  return out;
}

} // namespace adea::cli
