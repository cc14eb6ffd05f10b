#pragma once
// --json output: a report message printed as one JSON object with the proto's field names.
#include <google/protobuf/message.h>

#include <string>

namespace adea::cli {

std::string to_json(const google::protobuf::Message& report);

} // namespace adea::cli
