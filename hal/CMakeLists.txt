# hal/: the hardware seams (SpiBus, IrLink) and their backends. Nothing above knows which one.
adea_add_library(adea_hal
  virtual_port.cpp)
target_link_libraries(adea_hal PUBLIC adea_proto)
