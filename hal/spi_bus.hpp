#pragma once
// The seam to the e-puck's own microcontroller: one 40 ms SPI exchange, wheel speeds out, a sensor
// frame in. The actors above see only this interface; backends: virtual (the in-process world),
// Linux spidev, a remote world over TCP, an e-puck2's I2C under a Pi-puck (pipuck_backend).
#include <functional>

#include "adea/hal.pb.h"
#include "hal/frame.hpp"

namespace adea::hal {

// One exchange as the world makes it: the frame of this tick in, the command the world applies
// at its next tick out.
using WorldExchange = std::function<MotorSpeeds(const Frame&)>;

class SpiBus {
public:
  virtual ~SpiBus() = default;
  // Sends `command` and returns the frame the e-puck answered with in the same exchange.
  virtual proto::SensorFrame exchange(const proto::MotorCommand& command) = 0;
  // A backend whose world makes the exchanges itself, at each of its ticks and inside its own
  // tick event (the in-process world under the virtual clock: one event per tick for all robots
  // instead of a timer and a fiber wake-up each), takes `exchange` and returns true; the driver
  // then keeps no timer of its own. An empty `exchange` detaches (the driver is going). Other
  // backends return false: the driver exchanges on its own timer.
  virtual bool exchange_at_world_ticks(WorldExchange exchange) {
    (void)exchange;
    return false;
  }
};

} // namespace adea::hal
