#include "caligo/firmware/usb_device.hpp"

#include <linux/ioctl.h>
#include <linux/usbdevice_fs.h>
#include <sys/ioctl.h>
#include <umockdev.h>

#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include "caligo/firmware/field_clock.hpp"
#include "caligo/protocol/helios.hpp"
#include "caligo/protocol/transport.hpp"

namespace caligo::firmware {

namespace {

// The descriptors a real projector would report (USB 2.0 high speed, vendor class): device,
// then its one configuration with interface 0 and two bulk endpoints of 512-byte packets.
std::vector<std::uint8_t> descriptors(std::uint16_t vendor, std::uint16_t product) {
  return {18, 1, 0x00, 0x02, 0xff, 0x00, 0x00, 64, static_cast<std::uint8_t>(vendor & 0xff),
          static_cast<std::uint8_t>(vendor >> 8), static_cast<std::uint8_t>(product & 0xff),
          static_cast<std::uint8_t>(product >> 8), 0x00, 0x01, 0, 0, 0, 1,
          // configuration 1: 32 bytes in all, one interface, bus-powered 100 mA
          9, 2, 32, 0, 1, 1, 0, 0x80, 50,
          // interface 0: two endpoints, vendor specific
          9, 4, 0, 0, 2, 0xff, 0x00, 0x00, 0,
          // bulk OUT 0x01 and bulk IN 0x81, 512 bytes
          7, 5, 0x01, 2, 0x00, 0x02, 0, 7, 5, 0x81, 2, 0x00, 0x02, 0};
}

// A Helios's (its firmware's, full speed): interface 0 with no endpoints in alternate setting 0
// and, in setting 1, bulk OUT 0x02 and IN 0x81 (64 bytes), interrupt OUT 0x06 and IN 0x83 (32).
std::vector<std::uint8_t> helios_descriptors() {
  using namespace protocol::helios;
  return {18, 1, 0x00, 0x02, 0xff, 0x00, 0x00, 64, kVendor & 0xff, kVendor >> 8, kProduct & 0xff,
          kProduct >> 8, 0x00, 0x01, 0, 0, 0, 1,
          // configuration 1: 55 bytes in all, one interface, bus-powered 100 mA
          9, 2, 55, 0, 1, 1, 0, 0x80, 50,
          // interface 0, alternate settings 0 and 1
          9, 4, 0, 0, 0, 0xff, 0x00, 0x00, 0, 9, 4, 0, 1, 4, 0xff, 0x00, 0x00, 0,
          // the endpoints
          7, 5, kBulkOut, 2, 64, 0, 0, 7, 5, kBulkIn, 2, 64, 0, 0, 7, 5, kInterruptOut, 3, 32, 0, 1,
          7, 5, kInterruptIn, 3, 32, 0, 1};
}

struct Urb {
  UMockdevIoctlData* urb = nullptr;     // the client's struct usbdevfs_urb (a reference held)
  UMockdevIoctlData* buffer = nullptr;  // its buffer
};

}  // namespace

struct EmulatedUsbDevice::State {
  explicit State(UsbFunction& f) : function(f) {}
  UMockdevTestbed* testbed = nullptr;
  UMockdevIoctlBase* handler = nullptr;
  std::string syspath, devnode, root;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();

  std::mutex mu;
  UsbFunction& function;
  std::deque<Urb> pending_in;  // submitted, waiting for reply bytes
  std::deque<Urb> reapable;    // done, for the next reap
  bool unplugged = false;
  // Pulled out while a transfer's URBs are in flight: they all end with -ENODEV, and from the
  // next reap on the device is gone.
  bool unplugging = false;
  std::optional<std::uint64_t> unplug_at;
  std::uint64_t out_total = 0, in_total = 0;
  int releases = 0;

  std::uint64_t now_ns() const {
    return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                          std::chrono::steady_clock::now() - start)
                                          .count());
  }

  static usbdevfs_urb* urb_of(const Urb& u) { return reinterpret_cast<usbdevfs_urb*>(u.urb->data); }

  void finish(Urb u, int status, int actual) {
    usbdevfs_urb* urb = urb_of(u);
    urb->status = status;
    urb->actual_length = actual;
    reapable.push_back(u);
  }

  // What the function has for the waiting IN transfers, in the order they were submitted.
  void fill_in() {
    for (auto it = pending_in.begin(); it != pending_in.end();) {
      usbdevfs_urb* urb = urb_of(*it);
      const std::size_t n =
          function.in(urb->endpoint, std::span(reinterpret_cast<std::uint8_t*>(it->buffer->data),
                                               static_cast<std::size_t>(urb->buffer_length)));
      if (n == 0) {
        ++it;
        continue;
      }
      in_total += n;
      finish(*it, 0, static_cast<int>(n));
      it = pending_in.erase(it);
    }
  }

  void release(Urb& u) {
    if (u.buffer != nullptr) g_object_unref(u.buffer);
    if (u.urb != nullptr) g_object_unref(u.urb);
    u = {};
  }

  gboolean handle(UMockdevIoctlClient* client) {
    const gulong request = umockdev_ioctl_client_get_request(client);
    UMockdevIoctlData* arg = umockdev_ioctl_client_get_arg(client);
    const std::size_t size = _IOC_SIZE(request);
    GError* error = nullptr;
    UMockdevIoctlData* data = nullptr;
    if (size > 0 && request != USBDEVFS_DISCARDURB) {
      data = umockdev_ioctl_data_resolve(arg, 0, size, &error);
      if (data == nullptr) {
        std::fprintf(stderr, "emulated USB device: cannot read ioctl argument: %s\n",
                     error != nullptr ? error->message : "?");
        if (error != nullptr) g_error_free(error);
        umockdev_ioctl_client_complete(client, -1, EFAULT);
        return TRUE;
      }
    }
    const std::lock_guard lock(mu);
    switch (request) {
      case USBDEVFS_GET_CAPABILITIES:
        *reinterpret_cast<std::uint32_t*>(data->data) =
            USBDEVFS_CAP_BULK_CONTINUATION | USBDEVFS_CAP_NO_PACKET_SIZE_LIM |
            USBDEVFS_CAP_REAP_AFTER_DISCONNECT | USBDEVFS_CAP_ZERO_PACKET;
        umockdev_ioctl_client_complete(client, 0, 0);
        return TRUE;
      case USBDEVFS_RELEASEINTERFACE:
        ++releases;
        [[fallthrough]];
      case USBDEVFS_CLAIMINTERFACE:
      case USBDEVFS_CLEAR_HALT:
      case USBDEVFS_RESETEP:
      case USBDEVFS_SETINTERFACE:
      case USBDEVFS_SETCONFIGURATION:
        umockdev_ioctl_client_complete(client, unplugged ? -1 : 0, unplugged ? ENODEV : 0);
        return TRUE;
      case USBDEVFS_SUBMITURB: {
        if (unplugged) {
          umockdev_ioctl_client_complete(client, -1, ENODEV);
          return TRUE;
        }
        auto* urb = reinterpret_cast<usbdevfs_urb*>(data->data);
        if (!function.has_endpoint(urb->type, urb->endpoint) || urb->buffer_length < 0) {
          umockdev_ioctl_client_complete(client, -1, EINVAL);
          return TRUE;
        }
        Urb u;
        u.buffer = umockdev_ioctl_data_resolve(data, offsetof(usbdevfs_urb, buffer),
                                               static_cast<gsize>(urb->buffer_length), &error);
        if (u.buffer == nullptr) {
          if (error != nullptr) g_error_free(error);
          umockdev_ioctl_client_complete(client, -1, EFAULT);
          return TRUE;
        }
        g_object_ref(u.buffer);
        u.urb = static_cast<UMockdevIoctlData*>(g_object_ref(data));
        if (unplugging) {
          finish(u, -ENODEV, 0);
          umockdev_ioctl_client_complete(client, 0, 0);
          return TRUE;
        }
        if ((urb->endpoint & 0x80) == 0) {
          auto n = static_cast<std::uint64_t>(urb->buffer_length);
          int status = 0;
          const bool bulk = urb->type == USBDEVFS_URB_TYPE_BULK;
          if (bulk && unplug_at && out_total + n > *unplug_at) {
            // Pulled out part way through this transfer.
            n = *unplug_at > out_total ? *unplug_at - out_total : 0;
            status = -ENODEV;
            unplugging = true;
          }
          function.out(urb->endpoint,
                       std::span(reinterpret_cast<const std::uint8_t*>(u.buffer->data),
                                 static_cast<std::size_t>(n)));
          if (bulk) out_total += n;
          finish(u, status, static_cast<int>(n));
        } else {
          pending_in.push_back(u);
          fill_in();
        }
        umockdev_ioctl_client_complete(client, 0, 0);
        return TRUE;
      }
      case USBDEVFS_DISCARDURB: {
        // The argument is the URB's address in the client.
        const gulong address = *reinterpret_cast<const gulong*>(arg->data);
        for (auto it = pending_in.begin(); it != pending_in.end(); ++it) {
          if (it->urb->client_addr == address) {
            Urb u = *it;
            pending_in.erase(it);
            finish(u, -ENOENT, 0);
            umockdev_ioctl_client_complete(client, 0, 0);
            return TRUE;
          }
        }
        umockdev_ioctl_client_complete(client, -1, EINVAL);
        return TRUE;
      }
      case USBDEVFS_REAPURB:
      case USBDEVFS_REAPURBNDELAY: {
        if (unplugging) unplugged = true;
        if (unplugged) {
          // Whatever was in flight ends with the device.
          while (!pending_in.empty()) {
            finish(pending_in.front(), -ENODEV, 0);
            pending_in.pop_front();
          }
        } else {
          fill_in();
        }
        if (reapable.empty()) {
          umockdev_ioctl_client_complete(client, -1, unplugged ? ENODEV : EAGAIN);
          return TRUE;
        }
        Urb u = reapable.front();
        reapable.pop_front();
        umockdev_ioctl_data_set_ptr(data, 0, u.urb);
        umockdev_ioctl_client_complete(client, 0, 0);
        release(u);
        return TRUE;
      }
      default:
        umockdev_ioctl_client_complete(client, -1, ENOTTY);
        return TRUE;
    }
  }
};

namespace {

gboolean on_ioctl(UMockdevIoctlBase* /*handler*/, UMockdevIoctlClient* client, gpointer user) {
  return static_cast<EmulatedUsbDevice::State*>(user)->handle(client);
}

}  // namespace

bool EmulatedUsbDevice::available() {
  // umockdev_in_mock_environment() only turns true once a testbed exists; the preload is what
  // must be there before.
  const char* preload = std::getenv("LD_PRELOAD");
  return preload != nullptr && std::strstr(preload, "libumockdev-preload") != nullptr;
}

EmulatedUsbDevice::EmulatedUsbDevice(std::uint16_t vendor, std::uint16_t product,
                                     const std::vector<std::uint8_t>& descriptors,
                                     UsbFunction& function, int address)
    : state_(std::make_unique<State>(function)) {
  if (!available()) {
    throw std::runtime_error(
        "emulated USB device: run under umockdev-wrapper (LD_PRELOAD of umockdev)");
  }
  if (address < 1 || address > 127) throw std::invalid_argument("USB address must lie in 1..127");
  State& s = *state_;
  s.testbed = umockdev_testbed_new();
  gchar* root = umockdev_testbed_get_root_dir(s.testbed);
  s.root = root;
  g_free(root);
  char ids[2][8], addr[8], node[32];
  std::snprintf(ids[0], sizeof ids[0], "%04x", vendor);
  std::snprintf(ids[1], sizeof ids[1], "%04x", product);
  std::snprintf(addr, sizeof addr, "%d", address);
  std::snprintf(node, sizeof node, "/dev/bus/usb/001/%03d", address);
  s.devnode = node;
  const std::string name = "1-" + std::to_string(address);
  const std::string devnum = std::string(node).substr(std::strlen("/dev/bus/usb/001/"));
  gchar* sys = umockdev_testbed_add_device(
      s.testbed, "usb", name.c_str(), nullptr,
      // sysfs attributes
      "busnum", "1", "devnum", addr, "idVendor", ids[0], "idProduct", ids[1], "speed", "480",
      "bConfigurationValue", "1", "dev", ("189:" + std::to_string(address - 1)).c_str(), nullptr,
      // udev properties
      "BUSNUM", "001", "DEVNUM", devnum.c_str(), "DEVNAME", node, "DEVTYPE", "usb_device",
      "PRODUCT", (std::string(ids[0]) + "/" + ids[1] + "/100").c_str(), nullptr);
  if (sys == nullptr) throw std::runtime_error("emulated USB device: umockdev refused the device");
  s.syspath = sys;
  g_free(sys);
  std::vector<std::uint8_t> desc = descriptors;
  umockdev_testbed_set_attribute_binary(s.testbed, s.syspath.c_str(), "descriptors", desc.data(),
                                        static_cast<gint>(desc.size()));
  // The node itself: a plain file (libusb opens it; umockdev routes its ioctls to the handler).
  const std::string dir = s.root + "/dev/bus/usb/001";
  g_mkdir_with_parents(dir.c_str(), 0755);
  if (!g_file_set_contents((s.root + node).c_str(), reinterpret_cast<const char*>(desc.data()),
                           static_cast<gssize>(desc.size()), nullptr)) {
    throw std::runtime_error("emulated USB device: cannot create " + s.root + node);
  }
  s.handler = umockdev_ioctl_base_new();
  g_signal_connect(s.handler, "handle-ioctl", G_CALLBACK(on_ioctl), &s);
  GError* error = nullptr;
  if (!umockdev_testbed_attach_ioctl(s.testbed, node, s.handler, &error)) {
    const std::string why = error != nullptr ? error->message : "?";
    if (error != nullptr) g_error_free(error);
    throw std::runtime_error("emulated USB device: cannot attach to " + std::string(node) + ": " +
                             why);
  }
}

EmulatedUsbDevice::~EmulatedUsbDevice() {
  State& s = *state_;
  if (s.testbed != nullptr) {
    GError* error = nullptr;
    umockdev_testbed_detach_ioctl(s.testbed, s.devnode.c_str(), &error);
    if (error != nullptr) g_error_free(error);
  }
  {
    const std::lock_guard lock(s.mu);
    for (Urb& u : s.pending_in) s.release(u);
    for (Urb& u : s.reapable) s.release(u);
    s.pending_in.clear();
    s.reapable.clear();
  }
  if (s.handler != nullptr) g_object_unref(s.handler);
  if (s.testbed != nullptr) g_object_unref(s.testbed);
}

void EmulatedUsbDevice::with_function(const std::function<void(UsbFunction&)>& f) {
  const std::lock_guard lock(state_->mu);
  f(state_->function);
}

std::uint64_t EmulatedUsbDevice::now_ns() const {
  return state_->now_ns();
}

void EmulatedUsbDevice::unplug() {
  {
    const std::lock_guard lock(state_->mu);
    state_->unplugged = true;
  }
  umockdev_testbed_uevent(state_->testbed, state_->syspath.c_str(), "remove");
  umockdev_testbed_remove_device(state_->testbed, state_->syspath.c_str());
}

void EmulatedUsbDevice::unplug_after(std::size_t out_bytes) {
  const std::lock_guard lock(state_->mu);
  state_->unplug_at = out_bytes;
}

std::string EmulatedUsbDevice::devnode() const {
  return state_->devnode;
}
std::string EmulatedUsbDevice::root_dir() const {
  return state_->root;
}
std::uint64_t EmulatedUsbDevice::out_bytes() const {
  const std::lock_guard lock(state_->mu);
  return state_->out_total;
}
int EmulatedUsbDevice::interface_releases() const {
  const std::lock_guard lock(state_->mu);
  return state_->releases;
}
std::uint64_t EmulatedUsbDevice::in_bytes() const {
  const std::lock_guard lock(state_->mu);
  return state_->in_total;
}

// --- The projector: caligo's protocol on bulk OUT 0x01 and IN 0x81 -------------------------------

bool ProjectorUsbFunction::has_endpoint(std::uint8_t type, std::uint8_t endpoint) const {
  return type == USBDEVFS_URB_TYPE_BULK && (endpoint == 0x01 || endpoint == 0x81);
}

void ProjectorUsbFunction::out(std::uint8_t /*endpoint*/, std::span<const std::uint8_t> bytes) {
  fw_.receive(reader_, bytes, now_());
  collect();
}

std::size_t ProjectorUsbFunction::in(std::uint8_t /*endpoint*/, std::span<std::uint8_t> room) {
  const std::size_t n = std::min(room.size(), replies_.size());
  std::copy_n(replies_.begin(), n, room.begin());
  replies_.erase(replies_.begin(), replies_.begin() + static_cast<std::ptrdiff_t>(n));
  return n;
}

void ProjectorUsbFunction::collect() {
  const auto r = fw_.replies();
  replies_.insert(replies_.end(), r.begin(), r.end());
  fw_.clear_replies();
}

EmulatedUsbProjector::EmulatedUsbProjector(std::uint16_t vendor, std::uint16_t product,
                                           const FirmwareConfig& config, int address)
    : function_(config, [this] { return device_ ? device_->now_ns() : 0; }),
      device_(std::make_unique<EmulatedUsbDevice>(vendor, product, descriptors(vendor, product),
                                                  function_, address)) {}

EmulatedUsbProjector::~EmulatedUsbProjector() = default;

void EmulatedUsbProjector::with_firmware(const std::function<void(ProjectorFirmware&)>& f) {
  device_->with_function([&](UsbFunction&) {
    f(function_.firmware());
    function_.collect();
  });
}

// The time is read under the device's lock, so that no frame the ioctl thread hands the
// firmware meanwhile is later than the sync or tick.
void EmulatedUsbProjector::vsync() {
  with_firmware([&](ProjectorFirmware& fw) { fw.vsync(device_->now_ns()); });
}

void EmulatedUsbProjector::tick() {
  with_firmware([&](ProjectorFirmware& fw) { fw.tick(device_->now_ns()); });
}

// --- The Helios DAC ------------------------------------------------------------------------------

bool HeliosUsbFunction::has_endpoint(std::uint8_t type, std::uint8_t endpoint) const {
  using namespace protocol::helios;
  if (type == USBDEVFS_URB_TYPE_BULK) return endpoint == kBulkOut || endpoint == kBulkIn;
  if (type == USBDEVFS_URB_TYPE_INTERRUPT)
    return endpoint == kInterruptOut || endpoint == kInterruptIn;
  return false;
}

void HeliosUsbFunction::out(std::uint8_t endpoint, std::span<const std::uint8_t> bytes) {
  using namespace protocol::helios;
  if (endpoint == kInterruptOut) {
    if (auto a = dac_.control(bytes)) answers_.push_back(std::move(*a));
    return;
  }
  transfer_.insert(transfer_.end(), bytes.begin(), bytes.end());
  constexpr std::size_t kLongest = kMaxPoints * kPointBytes + kTrailerBytes;
  // libusb splits a long transfer into URBs of 16 KiB; the frame is whole when its trailer's
  // count gives its length (16 KiB is never 5 bytes more than whole points: 16379 = 7 · 2339 + 6).
  if (transfer_.size() >= kTrailerBytes) {
    const std::size_t n = transfer_.size();
    const std::size_t count = transfer_[n - 3] | (transfer_[n - 2] << 8);
    if (count * kPointBytes + kTrailerBytes == n) {
      dac_.frame(transfer_);
      transfer_.clear();
      return;
    }
  }
  if (transfer_.size() >= kLongest) {
    dac_.frame(transfer_);  // refused as malformed, counted
    transfer_.clear();
  }
}

std::size_t HeliosUsbFunction::in(std::uint8_t endpoint, std::span<std::uint8_t> room) {
  if (endpoint != protocol::helios::kInterruptIn || answers_.empty()) return 0;
  const std::vector<std::uint8_t>& a = answers_.front();
  const std::size_t n = std::min(room.size(), a.size());
  std::copy_n(a.begin(), n, room.begin());
  answers_.pop_front();
  return n;
}

EmulatedHeliosDac::EmulatedHeliosDac(std::string name, int address)
    : function_(std::move(name)),
      device_(std::make_unique<EmulatedUsbDevice>(protocol::helios::kVendor,
                                                  protocol::helios::kProduct, helios_descriptors(),
                                                  function_, address)) {}

EmulatedHeliosDac::~EmulatedHeliosDac() = default;

void EmulatedHeliosDac::with_dac(const std::function<void(HeliosDac&)>& f) {
  device_->with_function([&](UsbFunction&) { f(function_.dac()); });
}

void serve_usb_projector(EmulatedUsbProjector& device, const std::atomic<bool>& stop,
                         bool until_released, const ProjectorServeEvents& events) {
  using Clock = std::chrono::steady_clock;
  std::chrono::nanoseconds period{};
  std::uint32_t blanks_seen = 0;
  device.with_firmware([&](ProjectorFirmware& fw) {
    period = std::chrono::nanoseconds(fw.config().field_period_ns);
    blanks_seen = fw.status().watchdog_blanks;
  });
  FieldClock clock(period, Clock::now());
  while (!stop) {
    std::this_thread::sleep_until(clock.next());
    const FieldClock::Event e = clock.take(Clock::now());
    if (e == FieldClock::Event::none) continue;
    if (e == FieldClock::Event::vsync) {
      device.vsync();
    } else {
      device.tick();
    }
    device.with_firmware([&](ProjectorFirmware& fw) {
      const std::uint32_t blanks = fw.status().watchdog_blanks;
      if (blanks != blanks_seen) {
        blanks_seen = blanks;
        if (events.watchdog != nullptr) {
          events.watchdog(events.context, fw.field(), device.now_ns() - fw.last_heard_ns());
        }
      }
      if (e == FieldClock::Event::vsync && events.field != nullptr) {
        events.field(events.context, fw.field(), fw.executing_list_id());
      }
    });
    if (until_released && device.interface_releases() > 0) break;
  }
}

void serve_helios(EmulatedHeliosDac& device, const std::atomic<bool>& stop, bool until_released,
                  HeliosPlayedObserver played, void* played_context) {
  using Clock = std::chrono::steady_clock;
  auto last = Clock::now();
  while (!stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const auto now = Clock::now();
    device.with_dac([&](HeliosDac& dac) {
      dac.play(std::chrono::duration<double>(now - last).count(),
               [&](const protocol::helios::Point& p) {
                 if (played != nullptr) played(played_context, p);
               });
    });
    last = now;
    if (until_released && device.device().interface_releases() > 0) break;
  }
}

}  // namespace caligo::firmware
