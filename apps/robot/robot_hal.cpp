#include "apps/robot/robot_hal.hpp"

#include "apps/cli/options.hpp"
#include "hal/i2c_device.hpp"
#include "hal/mirrored_bus.hpp"
#include "hal/silent_ir_link.hpp"
#include "hal/spidev_backend.hpp"
#include "sim/config_error.hpp"

#include <cmath>
#include <exception>
#include <set>
#include <tuple>
#include <vector>

namespace adea::app {

namespace {

constexpr const char* kForms =
    "spidev:/dev/spidevB.C, tcp:HOST:PORT or "
    "pipuck:/dev/i2c-N[,ir=none|ir=tcp:HOST:PORT][,prox-gain=G][,prox-offset=O]";

RobotHal open_spidev(const std::string& path) {
  auto b = std::make_shared<hal::SpidevBackend>(std::make_unique<hal::LinuxSpiDevice>(path));
  RobotHal h;
  h.bus = b;
  h.link = b;
  h.stop_and_close = [b] { b->exchange(proto::MotorCommand{}); };
  h.stats = [b] {
    return "spi frames " + std::to_string(b->good_frames()) + " good, " +
           std::to_string(b->bad_crc_frames()) + " dropped for a bad CRC";
  };
  h.failure = [] { return std::optional<std::string>(); };
  return h;
}

std::string world_stats(const hal::TcpBackend& b) {
  return std::string("world connection ") + (b.connected() ? "up" : "lost") + ", " +
         std::to_string(b.reconnections()) + " reconnections";
}

RobotHal open_tcp(const HalSpec& spec, std::uint32_t robot_id, hal::TcpOptions tcp) {
  auto b = std::make_shared<hal::TcpBackend>(spec.host, spec.port, robot_id, std::move(tcp));
  RobotHal h;
  h.bus = b;
  h.link = b;
  h.stop_and_close = [b] { b->close(); };
  h.stats = [b] { return world_stats(*b); };
  h.failure = [b] { return b->failure(); };
  h.world_run = [b] { return b->world_run(); };
  h.world_speed = [b] { return b->world_speed(); };
  h.world_time_now_s = [b] { return b->world_time_now_s(); };
  return h;
}

// The e-puck2 first (a wrong device fails at once, before any world is reached), then the world
// that relays its genes, if asked for.
RobotHal open_pipuck(const HalSpec& spec, std::uint32_t robot_id, hal::TcpOptions tcp) {
  auto p = std::make_shared<hal::PipuckBackend>(std::make_unique<hal::LinuxI2cDevice>(spec.device),
                                                spec.pipuck);
  RobotHal h;
  if (!spec.ir_via_world) {
    auto silent = std::make_shared<hal::SilentIrLink>();
    h.bus = p;
    h.link = silent;
    h.stop_and_close = [p] { p->stop(); };
    h.stats = [p, silent] {
      return p->stats() + "; no IR link, " + std::to_string(silent->dropped()) + " genes not sent";
    };
    h.failure = [] { return std::optional<std::string>(); };
    return h;
  }
  auto world = std::make_shared<hal::TcpBackend>(spec.host, spec.port, robot_id, std::move(tcp));
  h.bus = std::make_shared<hal::MirroredBus>(p, world);
  h.link = world;
  h.stop_and_close = [p, world] {
    std::exception_ptr stop_failed; // the world is let go whatever the e-puck2 does
    try {
      p->stop();
    } catch (...) {
      stop_failed = std::current_exception();
    }
    world->close();
    if (stop_failed) {
      std::rethrow_exception(stop_failed);
    }
  };
  h.stats = [p, world] { return p->stats() + "; IR through the " + world_stats(*world); };
  h.failure = [world] { return world->failure(); };
  // The relay's run names the folder's world (adea merge), but its clock is not the robot's:
  // the e-puck2 drives real wheels at the wall's pace.
  h.world_run = [world] { return world->world_run(); };
  return h;
}

double pipuck_number(const std::string& key, const std::string& value, double min, double max) {
  const auto v = cli::parse_number(value);
  if (!v || !std::isfinite(*v) || *v < min || *v > max) {
    throw cli::UsageError("--hal pipuck: " + key + " must be a number in [" +
                          sim::format_number(min) + ", " + sim::format_number(max) + "], got '" +
                          value + "'");
  }
  return *v;
}

// "pipuck:" taken off: DEVICE[,KEY=VALUE]...
void parse_pipuck(const std::string& rest, HalSpec& s) {
  s.kind = HalKind::pipuck;
  const std::vector<std::string> items = cli::split_commas(rest);
  s.device = items[0];
  if (s.device.empty() || s.device.find('=') != std::string::npos) {
    throw cli::UsageError(
        "--hal pipuck: expected the I2C device first (pipuck:/dev/i2c-12), got '" + s.text + "'");
  }
  std::set<std::string> seen;
  for (std::size_t i = 1; i < items.size(); ++i) {
    const auto eq = items[i].find('=');
    const std::string key = items[i].substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : items[i].substr(eq + 1);
    if (eq == std::string::npos || value.empty()) {
      throw cli::UsageError("--hal pipuck: expected KEY=VALUE after a comma, got '" + items[i] +
                            "'");
    }
    if (!seen.insert(key).second) {
      throw cli::UsageError("--hal pipuck: " + key + " given twice");
    }
    if (key == "ir") {
      if (value.rfind("tcp:", 0) == 0) {
        try {
          std::tie(s.host, s.port) = hal::parse_host_port(value.substr(4));
        } catch (const std::invalid_argument& e) {
          throw cli::UsageError(std::string("--hal pipuck: ir=tcp: ") + e.what());
        }
        s.ir_via_world = true;
      } else if (value != "none") {
        throw cli::UsageError("--hal pipuck: ir must be none or tcp:HOST:PORT, got '" + value +
                              "'");
      }
    } else if (key == "prox-gain") {
      s.pipuck.proximity.gain = pipuck_number(key, value, 1e-3, 100);
    } else if (key == "prox-offset") {
      s.pipuck.proximity.offset = pipuck_number(key, value, -4095, 4095);
    } else {
      throw cli::UsageError("--hal pipuck: unknown option '" + key +
                            "' (ir, prox-gain, prox-offset)");
    }
  }
}

} // namespace

HalSpec parse_hal_spec(const std::string& text) {
  HalSpec s;
  s.text = text;
  if (text.rfind("spidev:", 0) == 0) {
    s.kind = HalKind::spidev;
    s.device = text.substr(7);
    if (s.device.empty()) {
      throw cli::UsageError("--hal: expected spidev:/dev/spidevB.C, got '" + text + "'");
    }
    return s;
  }
  if (text.rfind("tcp:", 0) == 0) {
    s.kind = HalKind::tcp;
    try {
      std::tie(s.host, s.port) = hal::parse_host_port(text.substr(4));
    } catch (const std::invalid_argument& e) {
      throw cli::UsageError(std::string("--hal: ") + e.what());
    }
    return s;
  }
  if (text.rfind("pipuck:", 0) == 0) {
    parse_pipuck(text.substr(7), s);
    return s;
  }
  throw cli::UsageError(std::string("--hal: expected ") + kForms + ", got '" + text + "'");
}

RobotHal open_robot_hal(const HalSpec& spec, std::uint32_t robot_id, hal::TcpOptions tcp) {
  switch (spec.kind) {
  case HalKind::spidev:
    return open_spidev(spec.device);
  case HalKind::pipuck:
    return open_pipuck(spec, robot_id, std::move(tcp));
  case HalKind::tcp:
    break;
  }
  return open_tcp(spec, robot_id, std::move(tcp));
}

} // namespace adea::app
