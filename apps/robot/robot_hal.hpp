#pragma once
// `adea-robot --hal`: which backend carries the robot's SPI exchanges and IR packets.
//   spidev:/dev/spidevB.C   a real e-puck under its Linux board (hal/spidev_frame.md)
//   tcp:HOST:PORT           a remote `adea world`
#include <functional>
#include <memory>
#include <string>

#include "hal/ir_link.hpp"
#include "hal/spi_bus.hpp"

namespace adea::app {

struct RobotHal {
  std::shared_ptr<hal::SpiBus> bus; // the same object as link: IR rides the SPI frame / socket
  std::shared_ptr<hal::IrLink> link;
  std::function<void()> close;        // after the last exchange (the stop frame)
  std::function<std::string()> stats; // one line for the exit report
};

// Throws cli::UsageError for a malformed spec, std::runtime_error if the backend cannot open.
RobotHal open_robot_hal(const std::string& spec, std::uint32_t robot_id);

} // namespace adea::app
