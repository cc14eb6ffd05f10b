#include "hal/wire_codec.hpp"

namespace adea::hal::wire {

void append_delimited(const google::protobuf::Message& message, std::string& out) {
  std::size_t n = message.ByteSizeLong();
  do {
    const auto low = static_cast<char>(n & 0x7F);
    n >>= 7;
    out.push_back(n != 0 ? static_cast<char>(low | 0x80) : low);
  } while (n != 0);
  message.AppendToString(&out);
}

Decoder::Status Decoder::next(google::protobuf::Message& message) {
  if (!error_.empty()) {
    return Status::error;
  }
  std::size_t length = 0;
  std::size_t i = consumed_;
  int shift = 0;
  for (;;) {
    if (i == buffer_.size()) {
      return Status::need_more;
    }
    const auto byte = static_cast<unsigned char>(buffer_[i++]);
    length |= static_cast<std::size_t>(byte & 0x7F) << shift;
    shift += 7;
    if (length > kMaxMessageBytes) {
      error_ = "message length over " + std::to_string(kMaxMessageBytes) + " bytes";
      return Status::error;
    }
    if ((byte & 0x80) == 0) {
      break;
    }
    if (shift >= 21) { // 3 varint bytes already cover 2 MiB, far past the limit
      error_ = "malformed length prefix";
      return Status::error;
    }
  }
  if (buffer_.size() - i < length) {
    return Status::need_more;
  }
  if (!message.ParseFromArray(buffer_.data() + i, static_cast<int>(length))) {
    error_ = "unparsable " + message.GetTypeName() + " of " + std::to_string(length) + " bytes";
    return Status::error;
  }
  consumed_ = i + length;
  if (consumed_ > 4096 && consumed_ * 2 > buffer_.size()) { // keep the buffer from growing
    buffer_.erase(0, consumed_);
    consumed_ = 0;
  }
  return Status::message;
}

} // namespace adea::hal::wire
