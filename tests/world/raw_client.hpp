#pragma once
// A blocking TCP client for tests, with every wait bounded: sends raw bytes or delimited
// messages to a world server and reads its delimited answers.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <string>

#include "adea/wire.pb.h"
#include "hal/wire_codec.hpp"

namespace adea::test {

class RawClient {
public:
  explicit RawClient(std::uint16_t port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~RawClient() { ::close(fd_); }
  RawClient(const RawClient&) = delete;
  RawClient& operator=(const RawClient&) = delete;

  bool connected() const { return connected_; }
  bool send_bytes(const std::string& bytes) {
    return ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL) ==
           static_cast<ssize_t>(bytes.size());
  }
  bool send(const google::protobuf::Message& m) {
    std::string bytes;
    hal::wire::append_delimited(m, bytes);
    return send_bytes(bytes);
  }
  bool hello(std::uint32_t id, std::uint32_t version = proto::WIRE_VERSION_CURRENT) {
    proto::RobotToWorld m;
    m.mutable_hello()->set_robot_id(id);
    m.mutable_hello()->set_protocol_version(version);
    return send(m);
  }
  // The next message within `timeout`; false on timeout or when the server closed.
  bool read(proto::WorldToRobot& m, std::chrono::milliseconds timeout = std::chrono::seconds(3)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      if (decoder_.next(m) == hal::wire::Decoder::Status::message) {
        return true;
      }
      if (!wait_readable(deadline)) {
        return false;
      }
      char buf[4096];
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) {
        closed_ = true;
        return false;
      }
      decoder_.feed(buf, static_cast<std::size_t>(n));
    }
  }
  // True if the server closes the connection within `timeout` (messages before it are read).
  bool closed_by_server(std::chrono::milliseconds timeout = std::chrono::seconds(3)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    proto::WorldToRobot m;
    while (!closed_ && std::chrono::steady_clock::now() < deadline) {
      read(m, std::chrono::duration_cast<std::chrono::milliseconds>(
                  deadline - std::chrono::steady_clock::now()));
    }
    return closed_;
  }

private:
  bool wait_readable(std::chrono::steady_clock::time_point deadline) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      return false;
    }
    pollfd p{fd_, POLLIN, 0};
    return ::poll(&p, 1, static_cast<int>(left.count())) > 0;
  }

  int fd_ = -1;
  bool connected_ = false;
  bool closed_ = false;
  hal::wire::Decoder decoder_;
};

} // namespace adea::test
