#include "apps/robot/robot_hal.hpp"

#include "apps/cli/options.hpp"
#include "hal/spidev_backend.hpp"
#include "hal/tcp_backend.hpp"

namespace adea::app {

RobotHal open_robot_hal(const std::string& spec, std::uint32_t robot_id) {
  RobotHal h;
  if (spec.rfind("spidev:", 0) == 0) {
    const std::string path = spec.substr(7);
    if (path.empty()) {
      throw cli::UsageError("--hal: expected spidev:/dev/spidevB.C, got '" + spec + "'");
    }
    auto b = std::make_shared<hal::SpidevBackend>(std::make_unique<hal::LinuxSpiDevice>(path));
    h.bus = b;
    h.link = b;
    h.close = [] {};
    h.stats = [b] {
      return "spi frames " + std::to_string(b->good_frames()) + " good, " +
             std::to_string(b->bad_crc_frames()) + " dropped for a bad CRC";
    };
    return h;
  }
  if (spec.rfind("tcp:", 0) == 0) {
    std::pair<std::string, std::uint16_t> where;
    try {
      where = hal::parse_host_port(spec.substr(4));
    } catch (const std::invalid_argument& e) {
      throw cli::UsageError(std::string("--hal: ") + e.what());
    }
    auto b = std::make_shared<hal::TcpBackend>(where.first, where.second, robot_id);
    h.bus = b;
    h.link = b;
    h.close = [b] { b->close(); };
    h.stats = [b] { return std::string("world connection ") + (b->connected() ? "up" : "lost"); };
    return h;
  }
  throw cli::UsageError("--hal: expected spidev:/dev/spidevB.C or tcp:HOST:PORT, got '" + spec +
                        "'");
}

} // namespace adea::app
