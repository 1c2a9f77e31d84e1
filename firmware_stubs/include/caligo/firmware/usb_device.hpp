// The projector firmware behind an emulated USB device, for tests and `caligo projectord --usb`:
// a umockdev testbed holds the device (its sysfs entry and descriptors: vendor-specific interface
// 0 with bulk OUT 0x01 and bulk IN 0x81), and an ioctl handler answers the usbdevfs calls that
// libusb makes on its node — URBs submitted, reaped and discarded — so that our real libusb
// transport enumerates, opens and drives it. OUT transfers feed the firmware's frame reader; its
// replies come back on IN transfers.
//
// Only in a process run under `umockdev-wrapper` (LD_PRELOAD of umockdev's library): available()
// says whether it is.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "caligo/firmware/projector_firmware.hpp"

namespace caligo::firmware {

class EmulatedUsbProjector {
 public:
  // Whether this process runs under umockdev's preload library.
  static bool available();

  // The device at bus 1, address `address`, with these ids; std::runtime_error when umockdev is
  // not available or the testbed cannot be made.
  EmulatedUsbProjector(std::uint16_t vendor, std::uint16_t product,
                       const FirmwareConfig& config = {}, int address = 2);
  ~EmulatedUsbProjector();
  EmulatedUsbProjector(const EmulatedUsbProjector&) = delete;
  EmulatedUsbProjector& operator=(const EmulatedUsbProjector&) = delete;

  // The firmware, under the device's lock (the ioctl handler runs on umockdev's thread).
  void with_firmware(const std::function<void(ProjectorFirmware&)>& f);
  // The vertical sync of the next field, on the device's clock (nanoseconds since it was made,
  // the clock its frames are received on).
  void vsync();
  // The watchdog between syncs (FieldClock's ticks).
  void tick();
  [[nodiscard]] std::uint64_t now_ns() const;

  // The device is pulled out: transfers in flight fail (-ENODEV), later ones cannot be
  // submitted, and the device leaves sysfs (a "remove" uevent).
  void unplug();
  // The same in the middle of the OUT transfer that carries byte number `out_bytes` (those
  // before it reach the firmware); the device stays listed in sysfs.
  void unplug_after(std::size_t out_bytes);

  [[nodiscard]] std::string devnode() const;   // /dev/bus/usb/001/00N
  [[nodiscard]] std::string root_dir() const;  // the testbed ($UMOCKDEV_DIR for other processes)
  [[nodiscard]] std::uint64_t out_bytes() const;
  [[nodiscard]] std::uint64_t in_bytes() const;
  // How often a host released interface 0 (closed the device).
  [[nodiscard]] int interface_releases() const;

  struct State;

 private:
  std::unique_ptr<State> state_;
};

}  // namespace caligo::firmware
