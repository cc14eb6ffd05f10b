#pragma once
// The world as a TCP server (`adea world`): the bodies of N e-pucks (sim::WorldPhysics) and the
// IR medium (sim::IrMedium, as the virtual swarm's WorldActor uses it), ticking on the wall clock
// (`speed` ticks of world time per tick of wall time), serving each connected `adea-robot
// --hal tcp:...` its SPI exchanges and IR packets (proto/adea/wire.proto). One Boost.Asio
// thread runs the ticks and every connection, so the world's state needs no lock.
//
// Robustness rules: a connection that sends anything but a valid Hello first, a wrong protocol
// version, an id out of range or already connected, a malformed, oversized (> 64 KiB) or
// out-of-order message, or that stops reading, is closed with a logged reason; nothing else
// changes. A robot whose connection ends keeps its body, standing still (wheels at zero); a new
// connection with the same id takes it over.
#include <utility> // before Boost.Asio 1.74, whose awaitable.hpp uses std::exchange unincluded

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hal/virtual_port.hpp"
#include "sim/ir_medium.hpp"
#include "sim/world_physics.hpp"
#include "world/world_tick.hpp"

namespace adea::proto {
class RobotToWorld;
} // namespace adea::proto

namespace adea::world {

struct WorldServerConfig {
  sim::WorldParams params;
  std::uint32_t robots = 4;
  std::uint64_t seed = 1;
  double speed = 1.0; // world seconds per wall second
  std::string host = "127.0.0.1";
  std::uint16_t port = 0;                      // 0: a free port, see port()
  std::function<void(const std::string&)> log; // empty: stderr
};

class WorldServer {
public:
  // Binds and listens; throws std::runtime_error naming host:port and the cause.
  explicit WorldServer(WorldServerConfig config);
  ~WorldServer();
  WorldServer(const WorldServer&) = delete;
  WorldServer& operator=(const WorldServer&) = delete;

  std::uint16_t port() const { return port_; }
  void run();  // serves until stop()
  void stop(); // any thread

  // For tests and the status line; safe from any thread.
  std::uint64_t ticks() const { return ticks_; }
  std::uint32_t connected() const { return connected_; }
  std::uint64_t closed_for_errors() const { return closed_for_errors_; }

private:
  struct Connection;
  void accept();
  void schedule_tick();
  void tick();
  // World time: the ticks run so far.
  double now_s() const { return static_cast<double>(physics_.tick()) * config_.params.tick_s; }
  void read(const std::shared_ptr<Connection>& c);
  void handle(const std::shared_ptr<Connection>& c, const proto::RobotToWorld& m);
  void send(const std::shared_ptr<Connection>& c, const google::protobuf::Message& m);
  void flush(const std::shared_ptr<Connection>& c);
  // Refuses (telling the peer why, if `tell`) and closes; logs `reason`.
  void close(const std::shared_ptr<Connection>& c, const std::string& reason, bool tell,
             bool error);
  void log(const std::string& line) const;

  WorldServerConfig config_;
  boost::asio::io_context io_;
  boost::asio::ip::tcp::acceptor acceptor_{io_};
  boost::asio::steady_timer timer_{io_};
  std::chrono::steady_clock::time_point next_tick_;
  std::uint16_t port_ = 0;

  sim::WorldPhysics physics_;
  sim::IrMedium medium_;
  IrCarrier carrier_;
  Ports ports_;                                    // one slot per body
  std::vector<std::shared_ptr<Connection>> owner_; // the connection driving each body
  std::vector<sim::WheelSpeeds> commands_;
  std::vector<proto::GenePacket> heard_;

  std::atomic<std::uint64_t> ticks_{0};
  std::atomic<std::uint32_t> connected_{0};
  std::atomic<std::uint64_t> closed_for_errors_{0};
  std::uint64_t next_connection_ = 0;
};

} // namespace adea::world
