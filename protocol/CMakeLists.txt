add_library(caligo_protocol
  src/can.cpp
  src/can_socket.cpp
  src/cigi.cpp
  src/codec.cpp
  src/crc32c.cpp
  src/ether_dream.cpp
  src/helios.cpp
  src/pcap.cpp
  src/intensity_code.cpp
  src/transport.cpp
  src/udp.cpp
  src/usb_transport.cpp
)
add_library(caligo::protocol ALIAS caligo_protocol)
target_include_directories(caligo_protocol PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
target_link_libraries(caligo_protocol PRIVATE $<BUILD_INTERFACE:caligo::warnings> PkgConfig::LIBUSB)
