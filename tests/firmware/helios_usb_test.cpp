// The Helios back end — our libusb code (protocol::HeliosUsb) and the host's link — against a
// Helios DAC behind a USB device emulated with umockdev (firmware::EmulatedHeliosDac). Run under
// umockdev-wrapper (CTest does); without it every test is skipped, or fails under CI=true.
#include <chrono>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "../support/ci.hpp"

#include "caligo/calligraphic/dac.hpp"
#include "caligo/firmware/usb_device.hpp"
#include "caligo/host/helios_link.hpp"
#include "caligo/protocol/helios.hpp"
#include "caligo/protocol/usb_transport.hpp"

namespace caligo {
namespace {

namespace hx = protocol::helios;
using namespace std::chrono_literals;

#define SKIP_WITHOUT_UMOCKDEV()                                                                  \
  if (!firmware::EmulatedHeliosDac::available()) {                                               \
    CALIGO_SKIP_OR_FAIL("needs umockdev's preload: run under umockdev-wrapper (as CTest does)"); \
  }

calligraphic::DacModel helios_model() {
  calligraphic::DacModel m = calligraphic::default_dac_model();
  m.intensity_bits = 8;
  return m;
}

std::vector<protocol::WirePoint> field_of(int lights) {
  const calligraphic::IntensityEncoding enc = calligraphic::default_projector().encoding();
  std::vector<protocol::WirePoint> f;
  for (int k = 0; k < lights; ++k) {
    protocol::WirePoint p;
    p.x = static_cast<std::int16_t>(-30000 + 4000 * k);
    p.y = static_cast<std::int16_t>(20000 - 3000 * k);
    p.code = enc.encode(1e-3 * (1 + k));
    f.push_back(p);
  }
  return f;
}

// Opened by its name (one testbed a process: one device); another name is refused with the
// names there are.
TEST(HeliosUsb, FoundAndNamedAnsweringItsVersion) {
  SKIP_WITHOUT_UMOCKDEV();
  firmware::EmulatedHeliosDac b("right", 4);
  auto dac = protocol::HeliosUsb::open("right");
  EXPECT_EQ(dac->dac_name(), "right");
  EXPECT_EQ(dac->firmware_version(), 6u);
  EXPECT_NE(dac->name().find("1209:e500"), std::string::npos) << dac->name();
  dac->close();
  try {
    (void)protocol::HeliosUsb::open("middle");
    FAIL() << "opened a Helios that is not there";
  } catch (const protocol::TransportError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("Helios DACs named 'right'"), std::string::npos) << what;
  }
}

// The frame's bytes on the wire are the DAC's points as the maker's layout has them, and the
// status follows the double buffer: ready, ready again once the first frame plays, busy while
// the second waits behind it, ready when the first's pass ends.
TEST(HeliosUsb, ExactFrameBytesAndTheStatusOfTheDoubleBuffer) {
  SKIP_WITHOUT_UMOCKDEV();
  firmware::EmulatedHeliosDac device;
  std::vector<hx::Frame> got;
  auto dac = protocol::HeliosUsb::open();
  EXPECT_TRUE(dac->ask(hx::Control::status).ready);
  // Two points written out by hand: (0x123, 0xABC) r 1 g 2 b 3 i 4 and (0xFFF, 0) all 255, at
  // 1000 points/s, flags 0.
  const std::vector<std::uint8_t> bytes = {0x12, 0x3A, 0xBC, 1,   2,    3,    4, 0xFF, 0xF0, 0x00,
                                           255,  255,  255,  255, 0xE8, 0x03, 2, 0,    0};
  std::vector<std::uint8_t> encoded;
  hx::encode_frame(
      encoded, std::vector<hx::Point>{{0x123, 0xABC, 1, 2, 3, 4}, {0xFFF, 0, 255, 255, 255, 255}},
      1000);
  EXPECT_EQ(encoded, bytes);
  dac->send_frame(bytes);
  device.with_dac([&](firmware::HeliosDac& d) {
    EXPECT_TRUE(d.playing());
    EXPECT_EQ(d.point_rate(), 1000);
    EXPECT_EQ(d.counters().points_received, 2u);
  });
  EXPECT_TRUE(dac->ask(hx::Control::status).ready);  // playing; the buffer is free
  dac->send_frame(bytes);
  EXPECT_FALSE(dac->ask(hx::Control::status).ready);  // buffered behind it
  device.with_dac([](firmware::HeliosDac& d) { d.play(0.0021, [](const hx::Point&) {}); });
  EXPECT_TRUE(dac->ask(hx::Control::status).ready);  // the pass ended; the second plays
  device.with_dac([](firmware::HeliosDac& d) {
    EXPECT_EQ(d.counters().frames_received, 2u);
    EXPECT_EQ(d.counters().frames_refused, 0u);
    EXPECT_EQ(d.counters().status_polls, 4u);
  });
}

// The link writes a list's field as one frame of exactly the converter's points, sees it drawn
// when the DAC is ready again, and paces by the DAC's own clock.
TEST(HeliosLink, EachListOneFrameOfTheConvertedPoints) {
  SKIP_WITHOUT_UMOCKDEV();
  firmware::EmulatedHeliosDac device;
  std::vector<hx::Point> received;
  device.with_dac([&](firmware::HeliosDac& d) {
    d.observe_received(
        [](void* v, const hx::Point& p) { static_cast<std::vector<hx::Point>*>(v)->push_back(p); },
        &received);
  });
  host::HeliosLink link(protocol::HeliosUsb::open(), helios_model(),
                        calligraphic::default_projector());
  const std::vector<protocol::WirePoint> field = field_of(6);
  std::atomic<bool> stop{false};
  std::thread clock([&] {
    auto last = std::chrono::steady_clock::now();
    while (!stop) {
      std::this_thread::sleep_for(1ms);
      const auto now = std::chrono::steady_clock::now();
      device.with_dac([&](firmware::HeliosDac& d) {
        d.play(std::chrono::duration<double>(now - last).count(), [](const hx::Point&) {});
      });
      last = now;
    }
  });
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(link.wait_drawn(link.commit(field), 500ms)) << k;
  link.finish(500ms);
  stop = true;
  clock.join();
  EXPECT_EQ(link.failure(), std::nullopt);
  EXPECT_EQ(link.stats().drawn, 3u);
  EXPECT_EQ(link.stats().lost, 0u);
  // What the DAC took: three frames, each the field's 500 DAC points in the Helios's units.
  std::vector<calligraphic::DacPoint> pts;
  calligraphic::DacFieldConverter(helios_model(), calligraphic::default_projector())
      .convert(field, pts);
  std::vector<std::uint8_t> want;
  std::vector<hx::Point> scratch;
  host::HeliosLink::encode(pts, 30000, scratch, want);
  const hx::Frame frame = hx::decode_frame(want);
  ASSERT_EQ(received.size(), 3 * frame.points.size());
  for (std::size_t k = 0; k < received.size(); ++k) {
    ASSERT_EQ(received[k], frame.points[k % frame.points.size()]) << k;
  }
  // The 12-bit position is the signed 16-bit one shifted, the drive its top 8 bits.
  EXPECT_EQ(frame.points[1].x, (pts[1].x + 32768) >> 4);
  EXPECT_EQ(frame.points[1].r, pts[1].r >> 8);
  device.with_dac([](firmware::HeliosDac& d) { EXPECT_EQ(d.counters().stops, 1u); });
}

// Pulled out in the middle of a frame: the link fails with libusb's error name, and nothing hangs.
TEST(HeliosLink, UnpluggedMidFrameFailsWithLibusbsErrorName) {
  SKIP_WITHOUT_UMOCKDEV();
  firmware::EmulatedHeliosDac device;
  device.device().unplug_after(1000);  // within the first frame's 3505 bytes
  host::HeliosLink link(protocol::HeliosUsb::open(), helios_model(),
                        calligraphic::default_projector());
  const auto t0 = std::chrono::steady_clock::now();
  link.commit(field_of(4));
  EXPECT_FALSE(link.wait_drawn(link.commit(field_of(4)), 500ms));
  ASSERT_TRUE(link.failure().has_value());
  EXPECT_NE(link.failure()->find("LIBUSB_ERROR_NO_DEVICE"), std::string::npos) << *link.failure();
  EXPECT_NE(link.failure()->find("frame (bulk OUT) after"), std::string::npos) << *link.failure();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1s);
  EXPECT_EQ(device.device().out_bytes(), 1000u);
  link.finish(10ms);
  EXPECT_EQ(link.stats().lost, 2u);
}

}  // namespace
}  // namespace caligo
