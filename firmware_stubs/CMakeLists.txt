add_library(caligo_firmware
  src/beam_sequencer.cpp
  src/ether_dream_dac.cpp
  src/helios_dac.cpp
  src/field_clock.cpp
  src/projector_firmware.cpp
  src/projector_server.cpp
)
add_library(caligo::firmware ALIAS caligo_firmware)
target_include_directories(caligo_firmware PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# Firmware depends on the protocol only, as real firmware would.
target_link_libraries(caligo_firmware PUBLIC caligo::protocol PRIVATE $<BUILD_INTERFACE:caligo::warnings>)

# The firmware behind a USB device emulated with umockdev (tests and `caligo projectord --usb`):
# a library of its own, since it needs umockdev and GLib, which the firmware itself never would.
find_package(PkgConfig REQUIRED)
pkg_check_modules(UMOCKDEV REQUIRED IMPORTED_TARGET umockdev-1.0 glib-2.0 gobject-2.0)
add_library(caligo_firmware_usb src/usb_device.cpp)
add_library(caligo::firmware_usb ALIAS caligo_firmware_usb)
target_link_libraries(caligo_firmware_usb
  PUBLIC caligo::firmware
  PRIVATE $<BUILD_INTERFACE:caligo::warnings> PkgConfig::UMOCKDEV)
