#pragma once
// Length-delimited protobuf framing for the TCP backend and the world server: a varint byte
// count, then the message. Encoding appends to a string; decoding is incremental, fed whatever
// bytes the socket gave, and refuses (never allocates for) a length over the limit.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <google/protobuf/message.h>

namespace adea::hal::wire {

inline constexpr std::size_t kMaxMessageBytes = 64 * 1024;

// Appends varint(size) + serialised message to `out`.
void append_delimited(const google::protobuf::Message& message, std::string& out);

class Decoder {
public:
  enum class Status { message, need_more, error };
  // Appends received bytes.
  void feed(const char* data, std::size_t n) { buffer_.append(data, n); }
  // Parses the next message into `message`: `message` if one was complete, `need_more` if not
  // yet, `error` (with error()) for an oversized length, a bad varint or unparsable bytes;
  // after an error the stream is unusable.
  Status next(google::protobuf::Message& message);
  const std::string& error() const { return error_; }

private:
  std::string buffer_;
  std::size_t consumed_ = 0;
  std::string error_;
};

} // namespace adea::hal::wire
