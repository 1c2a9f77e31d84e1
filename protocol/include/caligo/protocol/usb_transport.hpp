// The USB transport (libusb-1.0): the projector found by vendor and product id, its interface 0
// claimed, protocol frames out on the bulk OUT endpoint 0x01 and replies in on bulk IN 0x81
// (protocol/SPEC.md, Transports). Every libusb failure — no such device, access denied, a timeout
// on sending, the device unplugged mid-transfer — is a TransportError naming the device and the
// operation with libusb's own error name.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "caligo/protocol/helios.hpp"
#include "caligo/protocol/transport.hpp"

struct libusb_context;
struct libusb_device_handle;

namespace caligo::protocol {

struct UsbDeviceId {
  // pid.codes' vendor id with its test product id: a projector's own ids are configured.
  std::uint16_t vendor = 0x1209;
  std::uint16_t product = 0x0001;
};
inline constexpr unsigned char kUsbBulkOut = 0x01;
inline constexpr unsigned char kUsbBulkIn = 0x81;
inline constexpr int kUsbInterface = 0;

// "1209:0001" → the ids (hexadecimal, four digits each); std::invalid_argument otherwise.
UsbDeviceId parse_usb_id(const std::string& text);
std::string to_string(UsbDeviceId id);

class UsbTransport final : public Transport {
 public:
  // The first device with these ids; TransportError when there is none or it cannot be opened
  // and claimed. `send_timeout`: how long one bulk OUT transfer may take.
  static std::unique_ptr<UsbTransport> open(
      UsbDeviceId id, std::chrono::milliseconds send_timeout = std::chrono::milliseconds(1000));
  ~UsbTransport() override;
  UsbTransport(const UsbTransport&) = delete;
  UsbTransport& operator=(const UsbTransport&) = delete;

  void send(std::span<const std::uint8_t> bytes) override;
  // One bulk IN transfer of up to out.size() bytes (at least one packet's room: 512 bytes).
  std::size_t receive(std::span<std::uint8_t> out, std::chrono::milliseconds timeout) override;
  void close() override;
  [[nodiscard]] std::string name() const override { return name_; }

 private:
  UsbTransport(libusb_context* ctx, libusb_device_handle* handle, std::string name,
               std::chrono::milliseconds send_timeout);
  libusb_context* ctx_;
  libusb_device_handle* handle_;
  std::string name_;
  std::chrono::milliseconds send_timeout_;
};

// A Helios laser DAC over libusb (protocol/helios.hpp; docs/helios.md): the first with the Helios
// ids — or the one whose name is `name` — opened, interface 0 claimed in alternate setting 1,
// lingering answers drained, its firmware version and name asked. Every libusb failure is a
// TransportError naming the device, the operation and libusb's error name; an answer that does
// not parse is a helios::ParseError.
class HeliosUsb {
 public:
  static std::unique_ptr<HeliosUsb> open(
      const std::string& name = "",
      std::chrono::milliseconds timeout = std::chrono::milliseconds(100));
  ~HeliosUsb();
  HeliosUsb(const HeliosUsb&) = delete;
  HeliosUsb& operator=(const HeliosUsb&) = delete;

  // A frame's bytes (helios::encode_frame) in one bulk OUT transfer.
  void send_frame(std::span<const std::uint8_t> bytes);
  void send_control(helios::Control c, std::uint8_t value = 0);
  // A control that asks (status, firmware version, name), and its answer (answers to other
  // questions read on the way are skipped, at most three).
  helios::ControlAnswer ask(helios::Control c);
  void close();

  // "Helios 'caligo Helios' (USB 1209:e500, bus 1, device 3)"
  [[nodiscard]] std::string name() const;
  [[nodiscard]] const std::string& dac_name() const { return dac_name_; }
  [[nodiscard]] std::uint32_t firmware_version() const { return firmware_; }

 private:
  HeliosUsb(libusb_context* ctx, libusb_device_handle* handle, std::string usb_name,
            std::chrono::milliseconds timeout);
  libusb_context* ctx_;
  libusb_device_handle* handle_;
  std::string usb_name_, dac_name_;
  std::uint32_t firmware_ = 0;
  std::chrono::milliseconds timeout_;
};

}  // namespace caligo::protocol
