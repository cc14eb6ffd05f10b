# hal/: the hardware seams (SpiBus, IrLink) and their backends (virtual, spidev, tcp, pipuck).
# Nothing above knows which one.
adea_add_library(adea_hal
  epuck2_packet.cpp
  frame.cpp
  i2c_device_linux.cpp
  pipuck_backend.cpp
  spi_device_linux.cpp
  spi_frame.cpp
  spidev_backend.cpp
  tcp_backend.cpp
  virtual_port.cpp
  wire_codec.cpp)
target_link_libraries(adea_hal PUBLIC adea_proto Boost::headers Threads::Threads)
