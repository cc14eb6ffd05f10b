#pragma once
// The raw SPI device under the spidev backend: one full-duplex transfer of 16-bit words. An
// interface so that the backend can be tested against a fake e-puck, byte for byte.
#include <cstddef>
#include <cstdint>
#include <string>

namespace adea::hal {

class SpiDevice {
public:
  virtual ~SpiDevice() = default;
  // Clocks out `words` words of `tx` while clocking in as many into `rx`. Throws on I/O errors.
  virtual void transfer(const std::uint16_t* tx, std::uint16_t* rx, std::size_t words) = 0;
};

struct SpidevSettings {
  std::uint32_t speed_hz = 2'000'000;
  std::uint8_t mode = 0; // SPI_MODE_0
};

// Linux /dev/spidevB.C: 16 bits per word, one SPI_IOC_MESSAGE(1) per transfer.
class LinuxSpiDevice : public SpiDevice {
public:
  // Throws std::runtime_error naming the path and the failing step (open, mode, bits, speed).
  LinuxSpiDevice(const std::string& path, SpidevSettings settings = {});
  ~LinuxSpiDevice() override;
  LinuxSpiDevice(const LinuxSpiDevice&) = delete;
  LinuxSpiDevice& operator=(const LinuxSpiDevice&) = delete;
  void transfer(const std::uint16_t* tx, std::uint16_t* rx, std::size_t words) override;

private:
  std::string path_;
  int fd_ = -1;
  SpidevSettings settings_;
};

} // namespace adea::hal
