// The USB transport — our real libusb code — against the projector firmware behind a USB device
// emulated with umockdev (firmware_stubs/usb_device.hpp). Run under umockdev-wrapper (CTest
// does); without it every test is skipped with the reason.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <set>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "../support/ci.hpp"

#include "caligo/firmware/usb_device.hpp"
#include "caligo/host/projector_link.hpp"
#include "caligo/protocol/codec.hpp"
#include "caligo/protocol/usb_transport.hpp"

namespace caligo {
namespace {

using namespace std::chrono_literals;
using protocol::UsbDeviceId;

constexpr UsbDeviceId kId{0x1209, 0xca11};

#define SKIP_WITHOUT_UMOCKDEV()                                                                  \
  if (!firmware::EmulatedUsbProjector::available()) {                                            \
    CALIGO_SKIP_OR_FAIL("needs umockdev's preload: run under umockdev-wrapper (as CTest does)"); \
  }

// The frames that came back, until one satisfies `want` or the time is up.
template <class Want>
std::optional<protocol::Message> await(protocol::Transport& link, protocol::FrameReader& reader,
                                       Want want, std::chrono::milliseconds within = 2000ms) {
  std::vector<std::uint8_t> buf(4096);
  const auto until = std::chrono::steady_clock::now() + within;
  while (std::chrono::steady_clock::now() < until) {
    const std::size_t n = link.receive(buf, 50ms);
    reader.feed(std::span(buf.data(), n));
    while (auto d = reader.next()) {
      if (want(d->message)) return d->message;
    }
  }
  return std::nullopt;
}

std::vector<protocol::WirePoint> test_list(std::size_t n) {
  std::vector<protocol::WirePoint> p;
  for (std::size_t i = 0; i < n; ++i) {
    p.push_back({static_cast<std::int16_t>(i * 13 % 60000 - 30000),
                 static_cast<std::int16_t>(i * 29 % 60000 - 30000),
                 static_cast<std::uint16_t>(i * 7), false});
  }
  return p;
}

// Found by its ids, greeted, sent a 4000-point list in chunks: the firmware draws exactly that
// list at the next field and its STATUS says so.
TEST(UsbProjector, FoundByIdReceivesDisplayListsAndAnswersStatus) {
  SKIP_WITHOUT_UMOCKDEV();
  firmware::EmulatedUsbProjector device(kId.vendor, kId.product);
  auto link = protocol::UsbTransport::open(kId);
  EXPECT_NE(link->name().find("1209:ca11"), std::string::npos) << link->name();
  protocol::FrameReader reader;
  std::uint32_t seq = 1;
  link->send(protocol::encode_frame(protocol::Hello{1, 1}, seq++));
  const auto caps = await(*link, reader, [](const protocol::Message& m) {
    return std::holds_alternative<protocol::Capabilities>(m);
  });
  ASSERT_TRUE(caps.has_value()) << "no CAPABILITIES over USB";
  EXPECT_EQ(std::get<protocol::Capabilities>(*caps).version, 1);

  const std::vector<protocol::WirePoint> points = test_list(4000);
  std::uint32_t commit_seq = 0;
  link->send(protocol::encode_display_list(points, 7, 1, 2000, seq, &commit_seq));
  const auto ack = await(*link, reader, [&](const protocol::Message& m) {
    const auto* a = std::get_if<protocol::Ack>(&m);
    return a != nullptr && a->sequence == commit_seq;
  });
  ASSERT_TRUE(ack.has_value()) << "the commit was not acknowledged";
  device.vsync();
  device.with_firmware([&](firmware::ProjectorFirmware& fw) {
    EXPECT_EQ(fw.executing_list_id(), 7u);
    const auto drawn = fw.executing();
    ASSERT_EQ(drawn.size(), points.size());
    EXPECT_TRUE(std::equal(drawn.begin(), drawn.end(), points.begin()));
  });
  link->send(protocol::encode_frame(protocol::StatusRequest{}, seq++));
  const auto status = await(*link, reader, [](const protocol::Message& m) {
    return std::holds_alternative<protocol::Status>(m);
  });
  ASSERT_TRUE(status.has_value()) << "no STATUS over USB";
  EXPECT_EQ(std::get<protocol::Status>(*status).current_list, 7u);
  EXPECT_GE(device.out_bytes(), points.size() * protocol::kPointSize);
  EXPECT_GT(device.in_bytes(), 0u);
}

// projectord --usb-vid's loop (firmware::serve_usb_projector) under the host's own link over our
// libusb code: the lists the host saw drawn are the lists the device's fields drew (its field
// events, by id), and with until_released the loop ends once the host has closed the device.
TEST(UsbProjector, TheServeLoopDrawsTheHostsListsAndEndsWhenReleased) {
  SKIP_WITHOUT_UMOCKDEV();
  firmware::EmulatedUsbProjector device(kId.vendor, kId.product);
  std::atomic<bool> stop{false};
  std::mutex lock;
  std::set<std::uint32_t> drawn_by_device;
  firmware::ProjectorServeEvents events;
  struct Seen {
    std::mutex* lock;
    std::set<std::uint32_t>* ids;
  } seen{&lock, &drawn_by_device};
  events.context = &seen;
  events.field = [](void* c, std::uint32_t, std::uint32_t list) {
    auto& s = *static_cast<Seen*>(c);
    const std::lock_guard g(*s.lock);
    if (list != 0) s.ids->insert(list);
  };
  std::atomic<bool> ended{false};
  std::thread loop([&] {
    firmware::serve_usb_projector(device, stop, true, events);
    ended = true;
  });
  std::vector<std::uint32_t> drawn_by_host;
  {
    host::ProjectorLink link(protocol::UsbTransport::open(kId));
    for (std::uint32_t k = 1; k <= 8; ++k) {
      const std::uint32_t id = link.commit(test_list(50 + k));
      if (link.wait_drawn(id, 1000ms)) drawn_by_host.push_back(id);
    }
    link.finish(200ms);
  }  // the device closed: the loop ends by itself
  // It ends by itself within a second of the release (stop is only the test's guard).
  const auto until = std::chrono::steady_clock::now() + 1s;
  while (!ended && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(5ms);
  EXPECT_TRUE(ended) << "the loop ran on after the host released the device";
  stop = true;
  loop.join();
  EXPECT_GT(device.interface_releases(), 0);
  ASSERT_EQ(drawn_by_host.size(), 8u);
  const std::lock_guard g(lock);
  for (const std::uint32_t id : drawn_by_host) EXPECT_EQ(drawn_by_device.count(id), 1u) << id;
  for (const std::uint32_t id : drawn_by_device) {
    EXPECT_NE(std::find(drawn_by_host.begin(), drawn_by_host.end(), id), drawn_by_host.end())
        << "the device drew list " << id << " that the host never saw drawn";
  }
}

// Nothing to say: a receive times out cleanly (libusb cancels the transfer; the device gives
// it back) and returns no bytes; the link still works afterwards.
TEST(UsbProjector, ReceiveTimesOutCleanly) {
  SKIP_WITHOUT_UMOCKDEV();
  firmware::EmulatedUsbProjector device(kId.vendor, kId.product);
  auto link = protocol::UsbTransport::open(kId);
  std::vector<std::uint8_t> buf(1024);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(link->receive(buf, 60ms), 0u);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 50ms);
  protocol::FrameReader reader;
  link->send(protocol::encode_frame(protocol::Hello{1, 1}, 1));
  EXPECT_TRUE(await(*link, reader, [](const protocol::Message& m) {
                return std::holds_alternative<protocol::Capabilities>(m);
              }).has_value());
}

// Other ids: no such device, said so.
TEST(UsbProjector, OtherIdsAreNotFound) {
  SKIP_WITHOUT_UMOCKDEV();
  firmware::EmulatedUsbProjector device(kId.vendor, kId.product);
  try {
    (void)protocol::UsbTransport::open({0x1209, 0xbeef});
    FAIL() << "opened a device that is not there";
  } catch (const protocol::TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("USB 1209:beef: no such device"), std::string::npos)
        << e.what();
  }
}

// Pulled out in the middle of a list: the transfer fails with libusb's NO_DEVICE, so does every
// later one, and the firmware never draws the list it only half received.
TEST(UsbProjector, UnpluggedMidTransferIsACleanError) {
  SKIP_WITHOUT_UMOCKDEV();
  firmware::EmulatedUsbProjector device(kId.vendor, kId.product);
  auto link = protocol::UsbTransport::open(kId);
  device.unplug_after(10'000);
  std::uint32_t seq = 1;
  const std::vector<protocol::WirePoint> points = test_list(4000);
  try {
    link->send(protocol::encode_display_list(points, 3, 1, 4000, seq));
    FAIL() << "a transfer to an unplugged device succeeded";
  } catch (const protocol::TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("LIBUSB_ERROR_NO_DEVICE"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bulk OUT"), std::string::npos) << e.what();
  }
  EXPECT_THROW(link->send(protocol::encode_frame(protocol::StatusRequest{}, seq++)),
               protocol::TransportError);
  std::vector<std::uint8_t> buf(1024);
  EXPECT_THROW((void)link->receive(buf, 50ms), protocol::TransportError);
  device.vsync();
  device.with_firmware([](firmware::ProjectorFirmware& fw) {
    EXPECT_TRUE(fw.executing().empty());
    EXPECT_EQ(fw.executing_list_id(), 0u);
  });
  EXPECT_EQ(device.out_bytes(), 10'000u);
}

// Pulled out between transfers: the next one fails with NO_DEVICE, and the device is no longer
// there to be found.
TEST(UsbProjector, UnpluggedBetweenTransfersIsGone) {
  SKIP_WITHOUT_UMOCKDEV();
  firmware::EmulatedUsbProjector device(kId.vendor, kId.product);
  auto link = protocol::UsbTransport::open(kId);
  link->send(protocol::encode_frame(protocol::Hello{1, 1}, 1));
  device.unplug();
  try {
    link->send(protocol::encode_frame(protocol::StatusRequest{}, 2));
    FAIL() << "a transfer to an unplugged device succeeded";
  } catch (const protocol::TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("LIBUSB_ERROR_NO_DEVICE"), std::string::npos) << e.what();
  }
  link.reset();
  EXPECT_THROW((void)protocol::UsbTransport::open(kId), protocol::TransportError);
}

TEST(UsbIds, ParseAndPrint) {
  EXPECT_EQ(protocol::to_string(protocol::parse_usb_id("1209:CA11")), "1209:ca11");
  EXPECT_THROW(protocol::parse_usb_id("1209-ca11"), std::invalid_argument);
  EXPECT_THROW(protocol::parse_usb_id("12:34"), std::invalid_argument);
  EXPECT_THROW(protocol::parse_usb_id("1209:ca11x"), std::invalid_argument);
}

}  // namespace
}  // namespace caligo
