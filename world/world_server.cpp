#include "world/world_server.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/write.hpp>

#include <array>
#include <cstdio>
#include <deque>
#include <optional>
#include <stdexcept>

#include "adea/wire.pb.h"
#include "hal/wire_codec.hpp"

namespace adea::world {

namespace asio = boost::asio;
using asio::ip::tcp;

namespace {
// A robot that does not read its frames (25 per second) for this many messages is stuck.
constexpr std::size_t kMaxQueuedWrites = 2048;
} // namespace

struct WorldServer::Connection {
  explicit Connection(asio::io_context& io) : socket(io) {}
  tcp::socket socket;
  std::string peer;
  hal::wire::Decoder decoder;
  std::array<char, 4096> buf{};
  std::deque<std::string> writes;
  std::optional<std::uint32_t> robot; // set by a valid Hello
  bool closed = false;
  bool close_after_writes = false;
};

WorldServer::WorldServer(WorldServerConfig config)
    : config_(std::move(config)), physics_(config_.params, config_.robots, config_.seed),
      medium_(config_.params, config_.seed, config_.robots), owner_(config_.robots),
      commands_(config_.robots) {
  if (config_.robots < 1) {
    throw std::invalid_argument("--robots must be at least 1, got 0");
  }
  if (!(config_.speed > 0.0) || config_.speed > 1000.0) {
    throw std::invalid_argument("--speed must be in (0, 1000], got " +
                                std::to_string(config_.speed));
  }
  for (std::uint32_t i = 0; i < config_.robots; ++i) {
    ports_.push_back(std::make_shared<hal::VirtualPort>());
  }
  const std::string where = config_.host + ":" + std::to_string(config_.port);
  try {
    const tcp::endpoint endpoint(asio::ip::make_address(config_.host), config_.port);
    acceptor_.open(endpoint.protocol());
    acceptor_.set_option(tcp::acceptor::reuse_address(true));
    acceptor_.bind(endpoint);
    acceptor_.listen();
    port_ = acceptor_.local_endpoint().port();
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot listen on " + where + ": " + e.what());
  }
}

WorldServer::~WorldServer() = default;

void WorldServer::log(const std::string& line) const {
  if (config_.log) {
    config_.log(line);
  } else {
    std::fprintf(stderr, "adea world: %s\n", line.c_str());
  }
}

void WorldServer::run() {
  accept();
  next_tick_ = std::chrono::steady_clock::now();
  schedule_tick();
  io_.run();
}

void WorldServer::stop() {
  asio::post(io_, [this] {
    boost::system::error_code ec;
    acceptor_.close(ec);
    timer_.cancel();
    for (const auto& c : owner_) {
      if (c) {
        c->socket.close(ec);
      }
    }
    io_.stop();
  });
}

void WorldServer::accept() {
  auto c = std::make_shared<Connection>(io_);
  acceptor_.async_accept(c->socket, [this, c](boost::system::error_code ec) {
    if (ec) {
      if (ec != asio::error::operation_aborted) {
        log("accept: " + ec.message());
        accept();
      }
      return;
    }
    boost::system::error_code ignored;
    c->socket.set_option(tcp::no_delay(true), ignored);
    const auto remote = c->socket.remote_endpoint(ignored);
    c->peer = remote.address().to_string() + ":" + std::to_string(remote.port()) + " (#" +
              std::to_string(next_connection_++) + ")";
    read(c);
    accept();
  });
}

void WorldServer::schedule_tick() {
  // Absolute deadlines, so the world keeps its rate whatever a tick costs; after a stall (more
  // than 5 ticks late) it resumes from now rather than racing to catch up.
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(config_.params.tick_s / config_.speed));
  next_tick_ += period;
  const auto now = std::chrono::steady_clock::now();
  if (now - next_tick_ > 5 * period) {
    next_tick_ = now;
  }
  timer_.expires_at(next_tick_);
  timer_.async_wait([this](boost::system::error_code ec) {
    if (!ec) {
      tick();
      schedule_tick();
    }
  });
}

void WorldServer::tick() {
  // WorldActor::tick's steps (drive, collect transmissions, deliver, sense), on world time. Sensing
  // reads only the bodies, so it may come after the IR delivery here.
  read_commands(ports_, commands_);
  physics_.step(commands_);
  carrier_.collect(ports_, medium_);
  carrier_.deliver(now_s(), physics_, medium_, ports_);
  for (std::uint32_t i = 0; i < config_.robots; ++i) {
    heard_.clear();
    ports_[i]->take_received(heard_); // an unconnected body's genes are heard by no one
    const auto& c = owner_[i];
    if (!c) {
      continue;
    }
    proto::WorldToRobot frame;
    *frame.mutable_frame() = sense_frame(physics_, i);
    send(c, frame);
    for (const auto& p : heard_) {
      proto::WorldToRobot m;
      *m.mutable_ir_received() = p;
      send(c, m);
    }
  }
  ++ticks_;
}

void WorldServer::read(const std::shared_ptr<Connection>& c) {
  c->socket.async_read_some(
      asio::buffer(c->buf), [this, c](boost::system::error_code ec, std::size_t n) {
        if (c->closed) {
          return;
        }
        if (ec) {
          close(c, ec == asio::error::eof ? "disconnected" : "read: " + ec.message(), false, false);
          return;
        }
        c->decoder.feed(c->buf.data(), n);
        for (;;) {
          proto::RobotToWorld m;
          const auto status = c->decoder.next(m);
          if (status == hal::wire::Decoder::Status::need_more) {
            break;
          }
          if (status == hal::wire::Decoder::Status::error) {
            close(c, c->decoder.error(), false, true);
            return;
          }
          handle(c, m);
          if (c->closed || c->close_after_writes) {
            return;
          }
        }
        read(c);
      });
}

void WorldServer::handle(const std::shared_ptr<Connection>& c, const proto::RobotToWorld& m) {
  if (!c->robot) {
    if (!m.has_hello()) {
      close(c, "expected hello first, got message body " + std::to_string(m.body_case()), true,
            true);
      return;
    }
    const auto& h = m.hello();
    if (h.protocol_version() != proto::WIRE_VERSION_CURRENT) {
      close(c,
            "hello.protocol_version " + std::to_string(h.protocol_version()) +
                " is not the world's " + std::to_string(proto::WIRE_VERSION_CURRENT),
            true, true);
      return;
    }
    if (h.robot_id() >= config_.robots) {
      close(c,
            "hello.robot_id " + std::to_string(h.robot_id()) + " out of range 0.." +
                std::to_string(config_.robots - 1),
            true, true);
      return;
    }
    if (owner_[h.robot_id()]) {
      close(c, "hello.robot_id " + std::to_string(h.robot_id()) + " is already connected", true,
            true);
      return;
    }
    c->robot = h.robot_id();
    owner_[h.robot_id()] = c;
    ++connected_;
    proto::WorldToRobot welcome;
    welcome.mutable_welcome()->set_protocol_version(proto::WIRE_VERSION_CURRENT);
    welcome.mutable_welcome()->set_robots(config_.robots);
    welcome.mutable_welcome()->set_tick_s(config_.params.tick_s);
    send(c, welcome);
    log("robot " + std::to_string(h.robot_id()) + " connected from " + c->peer);
    return;
  }
  const auto& port = ports_[*c->robot];
  switch (m.body_case()) {
  case proto::RobotToWorld::kMotor:
    port->exchange(m.motor());
    return;
  case proto::RobotToWorld::kIrSend: {
    port->transmit(now_s(), m.ir_send());
    return;
  }
  case proto::RobotToWorld::kHello:
    close(c, "second hello on a connection of robot " + std::to_string(*c->robot), true, true);
    return;
  case proto::RobotToWorld::BODY_NOT_SET:
    close(c, "message with no body (malformed or from a newer protocol)", true, true);
    return;
  }
}

void WorldServer::send(const std::shared_ptr<Connection>& c, const google::protobuf::Message& m) {
  if (c->closed) {
    return;
  }
  if (c->writes.size() >= kMaxQueuedWrites) {
    close(c, "not reading: " + std::to_string(kMaxQueuedWrites) + " messages queued", false, true);
    return;
  }
  std::string bytes;
  hal::wire::append_delimited(m, bytes);
  c->writes.push_back(std::move(bytes));
  if (c->writes.size() == 1) {
    flush(c);
  }
}

void WorldServer::flush(const std::shared_ptr<Connection>& c) {
  asio::async_write(c->socket, asio::buffer(c->writes.front()),
                    [this, c](boost::system::error_code ec, std::size_t) {
                      if (c->closed) {
                        return;
                      }
                      if (ec) {
                        close(c, "write: " + ec.message(), false, false);
                        return;
                      }
                      c->writes.pop_front();
                      if (!c->writes.empty()) {
                        flush(c);
                      } else if (c->close_after_writes) {
                        c->closed = true;
                        boost::system::error_code ignored;
                        c->socket.shutdown(tcp::socket::shutdown_both, ignored);
                        c->socket.close(ignored);
                      }
                    });
}

void WorldServer::close(const std::shared_ptr<Connection>& c, const std::string& reason, bool tell,
                        bool error) {
  if (c->closed || c->close_after_writes) {
    return;
  }
  const std::string who = c->robot ? "robot " + std::to_string(*c->robot) : "connection";
  log(who + " from " + c->peer + " closed: " + reason);
  if (error) {
    ++closed_for_errors_;
  }
  if (c->robot && owner_[*c->robot] == c) {
    // The body stays where it is, wheels stopped, until a robot with this id connects again.
    ports_[*c->robot]->exchange(proto::MotorCommand{});
    owner_[*c->robot].reset();
    --connected_;
  }
  if (tell) {
    proto::WorldToRobot refused;
    refused.mutable_refused()->set_reason(reason);
    std::string bytes;
    hal::wire::append_delimited(refused, bytes);
    c->writes.push_back(std::move(bytes));
    c->close_after_writes = true;
    if (c->writes.size() == 1) {
      flush(c);
    }
    return;
  }
  c->closed = true;
  boost::system::error_code ignored;
  c->socket.close(ignored);
}

} // namespace adea::world
