#include "caligo/protocol/usb_transport.hpp"

#include <libusb.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace caligo::protocol {
namespace {

std::string usb_error(const std::string& where, int code) {
  return where + ": " + libusb_error_name(code) + " (" + libusb_strerror(code) + ")";
}

// One bulk transfer at most: the protocol's largest frame fits (SPEC.md: 64 KiB payload).
constexpr std::size_t kMostPerTransfer = 1u << 20;

}  // namespace

UsbDeviceId parse_usb_id(const std::string& text) {
  unsigned vendor = 0, product = 0;
  char extra = 0;
  if (text.size() != 9 || text[4] != ':' ||
      std::sscanf(text.c_str(), "%4x:%4x%c", &vendor, &product, &extra) != 2) {
    throw std::invalid_argument("'" + text + "': give the USB ids as VVVV:PPPP (hexadecimal)");
  }
  return {static_cast<std::uint16_t>(vendor), static_cast<std::uint16_t>(product)};
}

std::string to_string(UsbDeviceId id) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%04x:%04x", id.vendor, id.product);
  return buf;
}

std::unique_ptr<UsbTransport> UsbTransport::open(UsbDeviceId id,
                                                 std::chrono::milliseconds send_timeout) {
  const std::string who = "USB " + to_string(id);
  libusb_context* ctx = nullptr;
  if (const int r = libusb_init(&ctx); r != 0) throw TransportError(usb_error(who + ": init", r));
  libusb_device** list = nullptr;
  const ssize_t n = libusb_get_device_list(ctx, &list);
  if (n < 0) {
    libusb_exit(ctx);
    throw TransportError(usb_error(who + ": listing devices", static_cast<int>(n)));
  }
  libusb_device* found = nullptr;
  for (ssize_t i = 0; i < n; ++i) {
    libusb_device_descriptor d{};
    if (libusb_get_device_descriptor(list[i], &d) == 0 && d.idVendor == id.vendor &&
        d.idProduct == id.product) {
      found = list[i];
      break;
    }
  }
  if (found == nullptr) {
    libusb_free_device_list(list, 1);
    libusb_exit(ctx);
    throw TransportError(who + ": no such device (" + std::to_string(n) + " USB devices present)");
  }
  const int bus = libusb_get_bus_number(found), address = libusb_get_device_address(found);
  libusb_device_handle* handle = nullptr;
  const int r = libusb_open(found, &handle);
  libusb_free_device_list(list, 1);
  const std::string name =
      who + " (bus " + std::to_string(bus) + ", device " + std::to_string(address) + ")";
  if (r != 0) {
    libusb_exit(ctx);
    throw TransportError(usb_error(name + ": open", r));
  }
  if (const int c = libusb_claim_interface(handle, kUsbInterface); c != 0) {
    libusb_close(handle);
    libusb_exit(ctx);
    throw TransportError(usb_error(name + ": claiming interface 0", c));
  }
  return std::unique_ptr<UsbTransport>(new UsbTransport(ctx, handle, name, send_timeout));
}

UsbTransport::UsbTransport(libusb_context* ctx, libusb_device_handle* handle, std::string name,
                           std::chrono::milliseconds send_timeout)
    : ctx_(ctx), handle_(handle), name_(std::move(name)), send_timeout_(send_timeout) {}

UsbTransport::~UsbTransport() {
  close();
}

void UsbTransport::send(std::span<const std::uint8_t> bytes) {
  if (handle_ == nullptr) throw TransportError(name_ + ": closed");
  std::size_t at = 0;
  while (at < bytes.size()) {
    const std::size_t n = std::min(kMostPerTransfer, bytes.size() - at);
    int done = 0;
    const int r = libusb_bulk_transfer(
        handle_, kUsbBulkOut, const_cast<std::uint8_t*>(bytes.data() + at), static_cast<int>(n),
        &done, static_cast<unsigned>(send_timeout_.count()));
    if (r != 0) {
      throw TransportError(usb_error(name_ + ": bulk OUT after " + std::to_string(at + done) +
                                         " of " + std::to_string(bytes.size()) + " bytes",
                                     r));
    }
    at += static_cast<std::size_t>(done);
  }
}

std::size_t UsbTransport::receive(std::span<std::uint8_t> out, std::chrono::milliseconds timeout) {
  if (handle_ == nullptr) throw TransportError(name_ + ": closed");
  if (out.size() < 512) throw TransportError(name_ + ": bulk IN needs room for a 512-byte packet");
  int done = 0;
  const auto len = static_cast<int>(std::min<std::size_t>(out.size(), kMostPerTransfer));
  const int r =
      libusb_bulk_transfer(handle_, kUsbBulkIn, out.data(), len, &done,
                           static_cast<unsigned>(std::max<long long>(1, timeout.count())));
  if (r == LIBUSB_ERROR_TIMEOUT) return static_cast<std::size_t>(done);
  if (r != 0) throw TransportError(usb_error(name_ + ": bulk IN", r));
  return static_cast<std::size_t>(done);
}

void UsbTransport::close() {
  if (handle_ != nullptr) {
    libusb_release_interface(handle_, kUsbInterface);
    libusb_close(handle_);
    handle_ = nullptr;
  }
  if (ctx_ != nullptr) {
    libusb_exit(ctx_);
    ctx_ = nullptr;
  }
}

}  // namespace caligo::protocol
