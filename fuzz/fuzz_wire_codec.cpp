// The TCP wire codec (hal/wire_codec): the bytes a peer sends, decoded as the world server
// decodes a robot's (RobotToWorld) and as the tcp backend decodes the world's (WorldToRobot).
// Input: two bytes that choose how the stream is cut into reads, then the stream.
//
// Properties: however the stream is cut, the decoder yields the same messages and ends in the
// same state (need more, or the same error); once in error it stays there; every message it
// yields re-encodes to a stream that decodes to the same message.
//
// What the server does with a decoded message (WorldServer::handle) and what the backend does
// (TcpBackend::start_read) are private to classes that own a connected socket, so they cannot be
// reached here without a refactoring. What they hand a message to can: the world's handling of a
// connected robot's motor command and IR packet is its body's hal::VirtualPort, driven below as
// handle() and the world's tick drive it.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <google/protobuf/stubs/logging.h>

#include "adea/wire.pb.h"
#include "fuzz/check.hpp"
#include "hal/frame.hpp"
#include "hal/virtual_port.hpp"
#include "hal/wire_codec.hpp"

namespace {

namespace wire = adea::hal::wire;
using adea::fuzz::require;

struct Decoded {
  std::vector<std::string> messages; // each serialised
  bool error = false;
  std::string error_text;
};

// Feeds `stream` in reads whose sizes `next_size` chooses, taking every message after each read
// as the server's and the backend's read loops do.
template <typename M, typename NextSize>
Decoded decode(std::string_view stream, NextSize next_size) {
  Decoded out;
  wire::Decoder decoder;
  std::size_t fed = 0;
  while (fed < stream.size() && !out.error) {
    const std::size_t n = std::min(next_size(), stream.size() - fed);
    decoder.feed(stream.data() + fed, n);
    fed += n;
    for (;;) {
      M m;
      const auto status = decoder.next(m);
      if (status == wire::Decoder::Status::need_more) {
        break;
      }
      if (status == wire::Decoder::Status::error) {
        out.error = true;
        out.error_text = decoder.error();
        require(!out.error_text.empty(), "an error says what it is");
        M again;
        require(decoder.next(again) == wire::Decoder::Status::error, "an error is final");
        break;
      }
      out.messages.push_back(m.SerializeAsString());
    }
  }
  return out;
}

template <typename M>
std::vector<std::string> check_stream(std::string_view stream, std::uint32_t cut_seed) {
  const auto whole = decode<M>(stream, [&] { return stream.size(); });
  std::uint32_t state = cut_seed;
  const auto cut = decode<M>(stream, [&] {
    state = state * 1664525u + 1013904223u; // a fixed LCG: the cuts are the input's
    const std::uint32_t r = state >> 16;
    return (r & 3u) == 0 ? std::size_t{1} : std::size_t{1} + r % 300u;
  });
  require(whole.messages == cut.messages, "the same messages however the stream is cut");
  require(whole.error == cut.error && whole.error_text == cut.error_text,
          "the same end however the stream is cut");
  // Every message re-encoded, back to back: the same messages, and nothing left over.
  std::string again;
  for (const auto& bytes : whole.messages) {
    M m;
    require(m.ParseFromString(bytes), "a decoded message parses again");
    wire::append_delimited(m, again);
  }
  const auto re_decoded = decode<M>(again, [&] { return again.size(); });
  require(!re_decoded.error && re_decoded.messages == whole.messages,
          "decoded messages re-encode to themselves");
  return whole.messages;
}

// A connected robot's messages, as WorldServer::handle passes them to its body's port, then
// read back as the world's tick reads them.
void drive_port(const std::vector<std::string>& messages) {
  adea::hal::VirtualPort port;
  std::vector<adea::hal::TimedPacket> sent;
  double now_s = 0.0;
  std::size_t genes = 0;
  for (const auto& bytes : messages) {
    adea::proto::RobotToWorld m;
    m.ParseFromString(bytes);
    if (m.has_motor()) {
      // The port keeps the command's speeds, as plain numbers (fields it does not know are
      // nothing to a motor).
      port.exchange(m.motor());
      require(port.speeds() == adea::hal::speeds_of(m.motor()),
              "the port holds the last motor command");
    } else if (m.has_ir_send()) {
      port.transmit(now_s, m.ir_send());
      ++genes;
    }
    now_s += 0.04;
  }
  port.take_transmitted(sent);
  require(sent.size() == genes, "every gene sent reaches the medium");
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // protobuf logs each string field of invalid UTF-8 that it refuses; the refusal is what counts.
  google::protobuf::SetLogHandler(nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) {
    return 0;
  }
  const std::uint32_t cut_seed = data[0] | (std::uint32_t{data[1]} << 8);
  const std::string_view stream(reinterpret_cast<const char*>(data) + 2, size - 2);
  drive_port(check_stream<adea::proto::RobotToWorld>(stream, cut_seed));
  check_stream<adea::proto::WorldToRobot>(stream, cut_seed);
  return 0;
}
