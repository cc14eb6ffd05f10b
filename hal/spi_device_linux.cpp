#include <fcntl.h>
#include <linux/spi/spidev.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "hal/spi_device.hpp"

namespace adea::hal {

namespace {

[[noreturn]] void fail(const std::string& path, const char* step) {
  throw std::runtime_error("spidev " + path + ": " + step + ": " + std::strerror(errno));
}

} // namespace

LinuxSpiDevice::LinuxSpiDevice(const std::string& path, SpidevSettings settings)
    : path_(path), settings_(settings) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd_ < 0) {
    fail(path, "open");
  }
  std::uint8_t bits = 16; // the dsPIC's SPI is set to 16-bit words
  if (ioctl(fd_, SPI_IOC_WR_MODE, &settings_.mode) < 0) {
    ::close(fd_);
    fail(path, "SPI_IOC_WR_MODE");
  }
  if (ioctl(fd_, SPI_IOC_WR_BITS_PER_WORD, &bits) < 0) {
    ::close(fd_);
    fail(path, "SPI_IOC_WR_BITS_PER_WORD 16");
  }
  if (ioctl(fd_, SPI_IOC_WR_MAX_SPEED_HZ, &settings_.speed_hz) < 0) {
    ::close(fd_);
    fail(path, "SPI_IOC_WR_MAX_SPEED_HZ");
  }
}

LinuxSpiDevice::~LinuxSpiDevice() {
  if (fd_ >= 0) {
    ::close(fd_);
  }
}

void LinuxSpiDevice::transfer(const std::uint16_t* tx, std::uint16_t* rx, std::size_t words) {
  // With bits_per_word 16 spidev takes the buffer as native-endian 16-bit words, so the arrays
  // go as they are: word i leaves MSB first whatever the CPU's byte order.
  spi_ioc_transfer t{};
  t.tx_buf = reinterpret_cast<std::uintptr_t>(tx);
  t.rx_buf = reinterpret_cast<std::uintptr_t>(rx);
  t.len = static_cast<std::uint32_t>(words * sizeof(std::uint16_t));
  t.speed_hz = settings_.speed_hz;
  t.bits_per_word = 16;
  if (ioctl(fd_, SPI_IOC_MESSAGE(1), &t) < 0) {
    fail(path_, "SPI_IOC_MESSAGE");
  }
}

} // namespace adea::hal
