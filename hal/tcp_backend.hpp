#pragma once
// The TCP backend: the robot's SpiBus and IrLink bound to a remote `adea world` (proto/adea/
// wire.proto). The world pushes a sensor frame every tick; exchange() queues the wheel speeds
// and returns the newest frame without waiting for the network, as the virtual backend returns
// the world's last published frame. Genes go out as they are sent and come in as the world's
// medium delivers them. One Boost.Asio thread does all socket I/O; the calls are thread-safe.
#include <utility> // before Boost.Asio 1.74, whose awaitable.hpp uses std::exchange unincluded

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "hal/ir_link.hpp"
#include "hal/spi_bus.hpp"
#include "hal/wire_codec.hpp"

namespace adea::hal {

class TcpBackend : public SpiBus, public IrLink {
public:
  // Connects (retrying until `connect_timeout`, so a robot may start just before its world) and
  // handshakes. Throws std::runtime_error naming host:port and the cause: unreachable, refused
  // by the world (its reason), or a bad answer.
  TcpBackend(const std::string& host, std::uint16_t port, std::uint32_t robot_id,
             std::chrono::milliseconds connect_timeout = std::chrono::seconds(10));
  ~TcpBackend() override;
  TcpBackend(const TcpBackend&) = delete;
  TcpBackend& operator=(const TcpBackend&) = delete;

  proto::SensorFrame exchange(const proto::MotorCommand& command) override;
  void send(const proto::GenePacket& packet) override;
  void receive(std::vector<proto::GenePacket>& out) override;

  // Sends what is queued (waiting at most `grace`), then closes. Idempotent.
  void close(std::chrono::milliseconds grace = std::chrono::seconds(2));
  bool connected() const { return connected_; }
  std::uint32_t world_robots() const { return robots_; }

private:
  void write(const google::protobuf::Message& message); // any thread
  void start_write();                                   // io thread
  void start_read();                                    // io thread
  void lost(const std::string& why);                    // io thread

  boost::asio::io_context io_;
  boost::asio::ip::tcp::socket socket_{io_};
  std::thread thread_;
  std::atomic<bool> connected_{false};
  std::atomic<bool> closing_{false};
  std::uint32_t robots_ = 0;
  std::string where_;

  // io thread only
  std::deque<std::string> writes_;
  std::array<char, 4096> read_buf_{};
  wire::Decoder decoder_;

  std::mutex mutex_; // guards what the actors read
  proto::SensorFrame last_;
  std::vector<proto::GenePacket> rx_;
};

// "HOST:PORT" -> (host, port); throws std::invalid_argument naming the text.
std::pair<std::string, std::uint16_t> parse_host_port(const std::string& text);

} // namespace adea::hal
