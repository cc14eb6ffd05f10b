#include "hal/tcp_backend.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/write.hpp>

#include <cstdio>
#include <future>
#include <stdexcept>

#include "adea/wire.pb.h"
#include "hal/drain.hpp"

namespace adea::hal {

namespace asio = boost::asio;
using asio::ip::tcp;

std::pair<std::string, std::uint16_t> parse_host_port(const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    throw std::invalid_argument("expected HOST:PORT, got '" + text + "'");
  }
  const std::string port_text = text.substr(colon + 1);
  std::size_t used = 0;
  unsigned long port = 0;
  try {
    port = std::stoul(port_text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != port_text.size() || port > 65535) {
    throw std::invalid_argument("port in '" + text + "' must be 0..65535, got '" + port_text + "'");
  }
  return {text.substr(0, colon), static_cast<std::uint16_t>(port)};
}

namespace {

// Blocking read of one delimited message, before the I/O thread starts (the handshake).
bool read_one(tcp::socket& socket, wire::Decoder& decoder, google::protobuf::Message& m,
              std::string& error) {
  std::array<char, 512> buf{};
  for (;;) {
    switch (decoder.next(m)) {
    case wire::Decoder::Status::message:
      return true;
    case wire::Decoder::Status::error:
      error = decoder.error();
      return false;
    case wire::Decoder::Status::need_more:
      break;
    }
    boost::system::error_code ec;
    const std::size_t n = socket.read_some(asio::buffer(buf), ec);
    if (ec) {
      error = ec == asio::error::eof ? "closed by the world" : ec.message();
      return false;
    }
    decoder.feed(buf.data(), n);
  }
}

} // namespace

TcpBackend::TcpBackend(const std::string& host, std::uint16_t port, std::uint32_t robot_id,
                       std::chrono::milliseconds connect_timeout)
    : where_(host + ":" + std::to_string(port)) {
  tcp::resolver resolver(io_);
  boost::system::error_code ec;
  const auto endpoints = resolver.resolve(host, std::to_string(port), ec);
  if (ec) {
    throw std::runtime_error("world " + where_ + ": cannot resolve: " + ec.message());
  }
  const auto deadline = std::chrono::steady_clock::now() + connect_timeout;
  for (;;) {
    asio::connect(socket_, endpoints, ec);
    if (!ec || std::chrono::steady_clock::now() >= deadline) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (ec) {
    throw std::runtime_error("world " + where_ + ": cannot connect: " + ec.message());
  }
  socket_.set_option(tcp::no_delay(true)); // 40 ms cycles: no Nagle delay on small messages

  proto::RobotToWorld hello;
  hello.mutable_hello()->set_protocol_version(proto::WIRE_VERSION_CURRENT);
  hello.mutable_hello()->set_robot_id(robot_id);
  std::string bytes;
  wire::append_delimited(hello, bytes);
  asio::write(socket_, asio::buffer(bytes), ec);
  if (ec) {
    throw std::runtime_error("world " + where_ + ": sending hello: " + ec.message());
  }
  proto::WorldToRobot answer;
  std::string error;
  if (!read_one(socket_, decoder_, answer, error)) {
    throw std::runtime_error("world " + where_ + ": no welcome: " + error);
  }
  if (answer.has_refused()) {
    throw std::runtime_error("world " + where_ + " refused robot " + std::to_string(robot_id) +
                             ": " + answer.refused().reason());
  }
  if (!answer.has_welcome() || answer.welcome().protocol_version() != proto::WIRE_VERSION_CURRENT) {
    throw std::runtime_error("world " + where_ + ": expected a welcome of protocol version " +
                             std::to_string(proto::WIRE_VERSION_CURRENT));
  }
  robots_ = answer.welcome().robots();
  connected_ = true;
  start_read(); // the decoder may already hold frames sent right after the welcome
  thread_ = std::thread([this] { io_.run(); });
}

TcpBackend::~TcpBackend() {
  close();
}

proto::SensorFrame TcpBackend::exchange(const proto::MotorCommand& command) {
  proto::RobotToWorld m;
  *m.mutable_motor() = command;
  write(m);
  std::lock_guard lock(mutex_);
  return last_;
}

void TcpBackend::send(const proto::GenePacket& packet) {
  proto::RobotToWorld m;
  *m.mutable_ir_send() = packet;
  write(m);
}

void TcpBackend::receive(std::vector<proto::GenePacket>& out) {
  std::lock_guard lock(mutex_);
  drain(rx_, out);
}

void TcpBackend::write(const google::protobuf::Message& message) {
  if (!connected_ || closing_) {
    return; // the body is gone: nothing to drive
  }
  std::string bytes;
  wire::append_delimited(message, bytes);
  asio::post(io_, [this, bytes = std::move(bytes)]() mutable {
    writes_.push_back(std::move(bytes));
    if (writes_.size() == 1) {
      start_write();
    }
  });
}

void TcpBackend::start_write() {
  asio::async_write(socket_, asio::buffer(writes_.front()),
                    [this](boost::system::error_code ec, std::size_t) {
                      if (ec) {
                        lost("write: " + ec.message());
                        return;
                      }
                      writes_.pop_front();
                      if (!writes_.empty()) {
                        start_write();
                      } else if (closing_) {
                        socket_.shutdown(tcp::socket::shutdown_send, ec);
                      }
                    });
}

void TcpBackend::start_read() {
  for (;;) {
    proto::WorldToRobot m;
    const auto status = decoder_.next(m);
    if (status == wire::Decoder::Status::error) {
      lost("bad message from the world: " + decoder_.error());
      return;
    }
    if (status == wire::Decoder::Status::need_more) {
      break;
    }
    std::lock_guard lock(mutex_);
    if (m.has_frame()) {
      last_ = m.frame();
    } else if (m.has_ir_received()) {
      rx_.push_back(m.ir_received());
    }
  }
  socket_.async_read_some(
      asio::buffer(read_buf_), [this](boost::system::error_code ec, std::size_t n) {
        if (ec) {
          lost(ec == asio::error::eof ? std::string("closed by the world") : ec.message());
          return;
        }
        decoder_.feed(read_buf_.data(), n);
        start_read();
      });
}

void TcpBackend::lost(const std::string& why) {
  if (connected_.exchange(false) && !closing_) {
    std::fprintf(stderr, "adea-robot: world %s: connection lost: %s\n", where_.c_str(),
                 why.c_str());
  }
  boost::system::error_code ignored;
  socket_.close(ignored);
}

void TcpBackend::close(std::chrono::milliseconds grace) {
  if (!thread_.joinable()) {
    return;
  }
  // Flush: after the queued writes (a stop frame, typically) the send side is shut down; the
  // world then closes, the read fails, and io_.run() returns.
  asio::post(io_, [this] {
    closing_ = true;
    boost::system::error_code ec;
    if (writes_.empty()) {
      socket_.shutdown(tcp::socket::shutdown_send, ec);
    }
  });
  auto done = std::async(std::launch::async, [this] { thread_.join(); });
  if (done.wait_for(grace) != std::future_status::ready) {
    io_.stop(); // the world did not answer in time: give up on what is still queued
  }
  done.wait();
  connected_ = false;
}

} // namespace adea::hal
