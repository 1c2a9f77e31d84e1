// Devices emulated on USB with umockdev, for tests and `caligo projectord --usb-vid/--helios`: a
// umockdev testbed holds the device (its sysfs entry and descriptors), and an ioctl handler
// answers the usbdevfs calls that libusb makes on its node — URBs submitted, reaped and discarded,
// interfaces claimed — so that our real libusb code enumerates, opens and drives it. What the
// device does with its endpoints' bytes is a UsbFunction: caligo's projector firmware (bulk OUT
// 0x01 and IN 0x81 carrying protocol frames) or a Helios laser DAC (helios_dac.hpp).
//
// Only in a process run under `umockdev-wrapper` (LD_PRELOAD of umockdev's library): available()
// says whether it is.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "caligo/firmware/helios_dac.hpp"
#include "caligo/firmware/projector_firmware.hpp"
#include "caligo/firmware/projector_server.hpp"
#include "caligo/protocol/transport.hpp"

namespace caligo::firmware {

// What an emulated device does with its endpoints' bytes; called under the device's lock (on
// umockdev's thread, or in EmulatedUsbDevice::with_function).
class UsbFunction {
 public:
  virtual ~UsbFunction() = default;
  // Whether URBs of this usbdevfs type (USBDEVFS_URB_TYPE_BULK, _INTERRUPT) go to `endpoint`.
  [[nodiscard]] virtual bool has_endpoint(std::uint8_t type, std::uint8_t endpoint) const = 0;
  // An OUT URB's bytes (a transfer may come in several).
  virtual void out(std::uint8_t endpoint, std::span<const std::uint8_t> bytes) = 0;
  // Fills an IN URB on `endpoint`: the bytes moved, 0 when nothing waits (it stays pending).
  virtual std::size_t in(std::uint8_t endpoint, std::span<std::uint8_t> room) = 0;
};

class EmulatedUsbDevice {
 public:
  // Whether this process runs under umockdev's preload library.
  static bool available();

  // The device at bus 1, address `address`, with these ids and descriptors (device,
  // configuration, interfaces, endpoints), doing what `function` does (which must outlive it);
  // std::runtime_error when umockdev is not available or the testbed cannot be made.
  EmulatedUsbDevice(std::uint16_t vendor, std::uint16_t product,
                    const std::vector<std::uint8_t>& descriptors, UsbFunction& function,
                    int address = 2);
  ~EmulatedUsbDevice();
  EmulatedUsbDevice(const EmulatedUsbDevice&) = delete;
  EmulatedUsbDevice& operator=(const EmulatedUsbDevice&) = delete;

  // `f` run on the function under the device's lock.
  void with_function(const std::function<void(UsbFunction&)>& f);
  // The device's clock: nanoseconds since it was made.
  [[nodiscard]] std::uint64_t now_ns() const;

  // The device is pulled out: transfers in flight fail (-ENODEV), later ones cannot be
  // submitted, and the device leaves sysfs (a "remove" uevent).
  void unplug();
  // The same in the middle of the bulk OUT transfer that carries bulk OUT byte number
  // `out_bytes` (those before it reach the function); the device stays listed in sysfs.
  void unplug_after(std::size_t out_bytes);

  [[nodiscard]] std::string devnode() const;      // /dev/bus/usb/001/00N
  [[nodiscard]] std::string root_dir() const;     // the testbed ($UMOCKDEV_DIR for other processes)
  [[nodiscard]] std::uint64_t out_bytes() const;  // bulk OUT
  [[nodiscard]] std::uint64_t in_bytes() const;
  // How often a host released interface 0 (closed the device).
  [[nodiscard]] int interface_releases() const;

  struct State;

 private:
  std::unique_ptr<State> state_;
};

// The projector firmware as a USB function: protocol frames out on bulk 0x01, replies in on 0x81.
class ProjectorUsbFunction final : public UsbFunction {
 public:
  ProjectorUsbFunction(const FirmwareConfig& config, std::function<std::uint64_t()> now_ns)
      : fw_(config), now_(std::move(now_ns)) {}
  [[nodiscard]] bool has_endpoint(std::uint8_t type, std::uint8_t endpoint) const override;
  void out(std::uint8_t endpoint, std::span<const std::uint8_t> bytes) override;
  std::size_t in(std::uint8_t endpoint, std::span<std::uint8_t> room) override;
  ProjectorFirmware& firmware() { return fw_; }
  // The firmware's replies since, queued for IN transfers.
  void collect();

 private:
  ProjectorFirmware fw_;
  std::function<std::uint64_t()> now_;
  protocol::FrameReader reader_;
  std::deque<std::uint8_t> replies_;
};

// The projector firmware behind an emulated USB device (vendor-specific interface 0 with bulk OUT
// 0x01 and bulk IN 0x81), its fields driven by the caller's clock.
class EmulatedUsbProjector {
 public:
  static bool available() { return EmulatedUsbDevice::available(); }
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
  [[nodiscard]] std::uint64_t now_ns() const { return device_->now_ns(); }

  void unplug() { device_->unplug(); }
  void unplug_after(std::size_t out_bytes) { device_->unplug_after(out_bytes); }
  [[nodiscard]] std::string devnode() const { return device_->devnode(); }
  [[nodiscard]] std::string root_dir() const { return device_->root_dir(); }
  [[nodiscard]] std::uint64_t out_bytes() const { return device_->out_bytes(); }
  [[nodiscard]] std::uint64_t in_bytes() const { return device_->in_bytes(); }
  [[nodiscard]] int interface_releases() const { return device_->interface_releases(); }

 private:
  ProjectorUsbFunction function_;
  std::unique_ptr<EmulatedUsbDevice> device_;
};

// A Helios DAC as a USB function (protocol/helios.hpp): frames on bulk OUT 0x02 (a transfer's
// URBs gathered until its trailer's count matches its length), control packets on interrupt OUT
// 0x06, each answer a packet of its own on interrupt IN 0x83.
class HeliosUsbFunction final : public UsbFunction {
 public:
  explicit HeliosUsbFunction(std::string name) : dac_(std::move(name)) {}
  [[nodiscard]] bool has_endpoint(std::uint8_t type, std::uint8_t endpoint) const override;
  void out(std::uint8_t endpoint, std::span<const std::uint8_t> bytes) override;
  std::size_t in(std::uint8_t endpoint, std::span<std::uint8_t> room) override;
  HeliosDac& dac() { return dac_; }

 private:
  HeliosDac dac_;
  std::vector<std::uint8_t> transfer_;  // a frame's bytes so far
  std::deque<std::vector<std::uint8_t>> answers_;
};

// The Helios DAC behind an emulated USB device (1209:e500, interface 0 alternate setting 1 with
// its four endpoints), played on the caller's clock.
class EmulatedHeliosDac {
 public:
  static bool available() { return EmulatedUsbDevice::available(); }
  explicit EmulatedHeliosDac(std::string name = "caligo Helios", int address = 3);
  ~EmulatedHeliosDac();
  EmulatedHeliosDac(const EmulatedHeliosDac&) = delete;
  EmulatedHeliosDac& operator=(const EmulatedHeliosDac&) = delete;

  // The DAC, under the device's lock.
  void with_dac(const std::function<void(HeliosDac&)>& f);
  EmulatedUsbDevice& device() { return *device_; }

 private:
  HeliosUsbFunction function_;
  std::unique_ptr<EmulatedUsbDevice> device_;
};

// The emulated USB projector's fields on the steady clock at its firmware's field period (a
// vertical sync each field, FieldClock's ticks between), until `stop` is set or, with
// `until_released`, a host has released the device (closed it): `caligo projectord --usb-vid`.
// Of `events`, field and watchdog are told (frames arrive on umockdev's thread, unlogged).
void serve_usb_projector(EmulatedUsbProjector& device, const std::atomic<bool>& stop,
                         bool until_released, const ProjectorServeEvents& events = {});

// The emulated Helios played on the steady clock in steps of about a millisecond, each point
// played told to `played` (when given), until `stop` is set or, with `until_released`, a host has
// released the device: `caligo projectord --helios`.
using HeliosPlayedObserver = void (*)(void* context, const protocol::helios::Point& p);
void serve_helios(EmulatedHeliosDac& device, const std::atomic<bool>& stop, bool until_released,
                  HeliosPlayedObserver played = nullptr, void* played_context = nullptr);

}  // namespace caligo::firmware
