# Cross-compiling adea-robot for the e-puck's Linux board (ARM, hard float), with Debian's
# cross compiler:  apt-get install gcc-arm-linux-gnueabihf g++-arm-linux-gnueabihf
# and the board's libraries (protobuf, Boost.Fiber/Context, SQLite) for armhf in a sysroot:
#   dpkg --add-architecture armhf && apt-get update &&
#   apt-get install libprotobuf-dev:armhf libboost-fiber-dev:armhf libsqlite3-dev:armhf
#   (and protobuf-compiler for the build host)
# Use:  cmake -S . -B build-arm -G Ninja -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-arm-linux-gnueabihf.cmake \
#         -DADEA_TESTS=OFF -DADEA_NATIVE=OFF && cmake --build build-arm --target adea-robot
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(CMAKE_C_COMPILER arm-linux-gnueabihf-gcc)
set(CMAKE_CXX_COMPILER arm-linux-gnueabihf-g++)

# Debian's multiarch layout: armhf headers and libraries beside the host's. Set
# ADEA_ARM_SYSROOT to use a board image's root instead.
if(DEFINED ADEA_ARM_SYSROOT)
  set(CMAKE_SYSROOT ${ADEA_ARM_SYSROOT})
endif()
set(CMAKE_LIBRARY_ARCHITECTURE arm-linux-gnueabihf)
set(CMAKE_FIND_ROOT_PATH /usr/arm-linux-gnueabihf /usr/lib/arm-linux-gnueabihf)

# Programs (protoc) from the build host; libraries and headers from the target only.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
