#include "caligo/protocol/usb_transport.hpp"

#include <libusb.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>

namespace caligo::protocol {
namespace {

std::string usb_error(const std::string& where, int code) {
  return where + ": " + libusb_error_name(code) + " (" + libusb_strerror(code) + ")";
}

std::string hex_code(unsigned v) {
  char b[8];
  std::snprintf(b, sizeof b, "0x%02x", v);
  return b;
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

namespace {

// The devices with these ids, opened in bus order from the `skip`th on: the first that opens.
struct Opened {
  libusb_device_handle* handle = nullptr;
  std::string name;       // "USB 1209:0001 (bus 1, device 2)"
  std::size_t index = 0;  // among the devices with these ids
};
std::optional<Opened> open_matching(libusb_context* ctx, std::uint16_t vendor,
                                    std::uint16_t product, std::size_t skip,
                                    std::string& listing_error, int& devices) {
  const std::string who = "USB " + to_string(UsbDeviceId{vendor, product});
  libusb_device** list = nullptr;
  const ssize_t n = libusb_get_device_list(ctx, &list);
  if (n < 0) {
    listing_error = usb_error(who + ": listing devices", static_cast<int>(n));
    return std::nullopt;
  }
  devices = static_cast<int>(n);
  std::optional<Opened> out;
  std::size_t seen = 0;
  for (ssize_t i = 0; i < n && !out; ++i) {
    libusb_device_descriptor d{};
    if (libusb_get_device_descriptor(list[i], &d) != 0 || d.idVendor != vendor ||
        d.idProduct != product) {
      continue;
    }
    if (seen++ < skip) continue;
    const int bus = libusb_get_bus_number(list[i]), address = libusb_get_device_address(list[i]);
    const std::string name =
        who + " (bus " + std::to_string(bus) + ", device " + std::to_string(address) + ")";
    libusb_device_handle* handle = nullptr;
    if (const int r = libusb_open(list[i], &handle); r != 0) {
      listing_error = usb_error(name + ": open", r);
      break;
    }
    out = Opened{handle, name, seen - 1};
  }
  libusb_free_device_list(list, 1);
  return out;
}

}  // namespace

std::unique_ptr<UsbTransport> UsbTransport::open(UsbDeviceId id,
                                                 std::chrono::milliseconds send_timeout) {
  const std::string who = "USB " + to_string(id);
  libusb_context* ctx = nullptr;
  if (const int r = libusb_init(&ctx); r != 0) throw TransportError(usb_error(who + ": init", r));
  std::string error;
  int devices = 0;
  const std::optional<Opened> o = open_matching(ctx, id.vendor, id.product, 0, error, devices);
  if (!o) {
    libusb_exit(ctx);
    throw TransportError(!error.empty() ? error
                                        : who + ": no such device (" + std::to_string(devices) +
                                              " USB devices present)");
  }
  if (const int c = libusb_claim_interface(o->handle, kUsbInterface); c != 0) {
    libusb_close(o->handle);
    libusb_exit(ctx);
    throw TransportError(usb_error(o->name + ": claiming interface 0", c));
  }
  return std::unique_ptr<UsbTransport>(new UsbTransport(ctx, o->handle, o->name, send_timeout));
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

HeliosUsb::HeliosUsb(libusb_context* ctx, libusb_device_handle* handle, std::string usb_name,
                     std::chrono::milliseconds timeout)
    : ctx_(ctx), handle_(handle), usb_name_(std::move(usb_name)), timeout_(timeout) {}

HeliosUsb::~HeliosUsb() {
  close();
}

std::unique_ptr<HeliosUsb> HeliosUsb::open(const std::string& name,
                                           std::chrono::milliseconds timeout) {
  const std::string who =
      "Helios (USB " + to_string(UsbDeviceId{helios::kVendor, helios::kProduct}) + ")";
  std::vector<std::string> others;  // the names of Helios DACs that were not the one asked for
  for (std::size_t skip = 0;; ++skip) {
    libusb_context* ctx = nullptr;
    if (const int r = libusb_init(&ctx); r != 0) throw TransportError(usb_error(who + ": init", r));
    std::string error;
    int devices = 0;
    const std::optional<Opened> o =
        open_matching(ctx, helios::kVendor, helios::kProduct, skip, error, devices);
    if (!o) {
      libusb_exit(ctx);
      if (!error.empty()) throw TransportError(error);
      std::string why =
          who + ": no such device (" + std::to_string(devices) + " USB devices present";
      if (!others.empty()) {
        why += "; Helios DACs named";
        for (const std::string& n : others) why += " '" + n + "'";
      }
      throw TransportError(why + ")");
    }
    const std::string usb_name = o->name.substr(4);  // without "USB "
    if (const int c = libusb_claim_interface(o->handle, helios::kInterface); c != 0) {
      libusb_close(o->handle);
      libusb_exit(ctx);
      throw TransportError(usb_error("Helios " + usb_name + ": claiming interface 0", c));
    }
    if (const int a =
            libusb_set_interface_alt_setting(o->handle, helios::kInterface, helios::kAltSetting);
        a != 0) {
      libusb_release_interface(o->handle, helios::kInterface);
      libusb_close(o->handle);
      libusb_exit(ctx);
      throw TransportError(usb_error("Helios " + usb_name + ": alternate setting 1", a));
    }
    std::unique_ptr<HeliosUsb> dac(new HeliosUsb(ctx, o->handle, usb_name, timeout));
    // Answers left from a session before are read and dropped.
    std::uint8_t stale[helios::kControlAnswerBytes];
    int got = 0;
    while (libusb_interrupt_transfer(o->handle, helios::kInterruptIn, stale, sizeof stale, &got,
                                     5) == 0) {
    }
    dac->firmware_ = dac->ask(helios::Control::firmware_version).firmware;
    dac->dac_name_ = dac->ask(helios::Control::name).name;
    dac->send_control(helios::Control::sdk_version, 6);
    if (name.empty() || dac->dac_name_ == name) return dac;
    others.push_back(dac->dac_name_);
  }
}

std::string HeliosUsb::name() const {
  return "Helios '" + dac_name_ + "' (" + usb_name_ + ")";
}

void HeliosUsb::send_frame(std::span<const std::uint8_t> bytes) {
  if (handle_ == nullptr) throw TransportError(name() + ": closed");
  int done = 0;
  // The SDK's allowance: 8 ms and a millisecond per 32 bytes.
  const auto limit =
      static_cast<unsigned>(8 + bytes.size() / 32) + static_cast<unsigned>(timeout_.count());
  const int r =
      libusb_bulk_transfer(handle_, helios::kBulkOut, const_cast<std::uint8_t*>(bytes.data()),
                           static_cast<int>(bytes.size()), &done, limit);
  if (r != 0) {
    throw TransportError(usb_error(name() + ": frame (bulk OUT) after " + std::to_string(done) +
                                       " of " + std::to_string(bytes.size()) + " bytes",
                                   r));
  }
}

void HeliosUsb::send_control(helios::Control c, std::uint8_t value) {
  if (handle_ == nullptr) throw TransportError(name() + ": closed");
  std::array<std::uint8_t, 2> b = helios::encode_control(c, value);
  int done = 0;
  const int r = libusb_interrupt_transfer(handle_, helios::kInterruptOut, b.data(), 2, &done,
                                          static_cast<unsigned>(timeout_.count()));
  if (r != 0 || done != 2) {
    throw TransportError(usb_error(name() + ": control " + hex_code(b[0]) + " (interrupt OUT)",
                                   r != 0 ? r : LIBUSB_ERROR_IO));
  }
}

helios::ControlAnswer HeliosUsb::ask(helios::Control c) {
  send_control(c);
  for (int tries = 0; tries < 4; ++tries) {
    std::uint8_t b[helios::kControlAnswerBytes];
    int got = 0;
    const int r = libusb_interrupt_transfer(handle_, helios::kInterruptIn, b, sizeof b, &got,
                                            static_cast<unsigned>(timeout_.count()));
    if (r != 0) throw TransportError(usb_error(name() + ": answer (interrupt IN)", r));
    const helios::ControlAnswer a =
        helios::decode_answer(std::span<const std::uint8_t>(b, static_cast<std::size_t>(got)));
    if (a.control == c) return a;
  }
  throw helios::ParseError("answers to other questions than the one asked");
}

void HeliosUsb::close() {
  if (handle_ != nullptr) {
    libusb_release_interface(handle_, helios::kInterface);
    libusb_close(handle_);
    handle_ = nullptr;
  }
  if (ctx_ != nullptr) {
    libusb_exit(ctx_);
    ctx_ = nullptr;
  }
}

}  // namespace caligo::protocol
