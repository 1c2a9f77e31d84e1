// The emulated Helios's double buffer and controls (firmware/helios_dac.hpp), frame by frame.
#include "caligo/firmware/helios_dac.hpp"

#include <vector>

#include <gtest/gtest.h>

namespace caligo::firmware {
namespace {

namespace hx = protocol::helios;

std::vector<std::uint8_t> frame(std::uint16_t x, std::size_t points, std::uint16_t rate,
                                std::uint8_t flags = 0) {
  std::vector<hx::Point> p(points, hx::Point{x, 0, 255, 255, 255, 255});
  std::vector<std::uint8_t> out;
  hx::encode_frame(out, p, rate, flags);
  return out;
}

bool ready(HeliosDac& dac) {
  const std::uint8_t status[2] = {0x03, 0};
  return dac.control(status)->at(1) == 1;
}

std::vector<std::uint16_t> play(HeliosDac& dac, double seconds) {
  std::vector<std::uint16_t> xs;
  dac.play(seconds, [&](const hx::Point& p) { xs.push_back(p.x); });
  return xs;
}

TEST(HeliosDac, DoubleBufferedFramesLoopUntilTheNextTakesOver) {
  HeliosDac dac;
  EXPECT_TRUE(ready(dac));
  dac.frame(frame(1, 3, 1000));  // plays at once
  EXPECT_TRUE(ready(dac));
  dac.frame(frame(2, 2, 1000));  // buffered behind it
  EXPECT_FALSE(ready(dac));
  dac.frame(frame(3, 2, 1000));  // refused: the buffer is full
  EXPECT_EQ(dac.counters().frames_refused, 1u);
  // 1 ms a point: frame 1's pass (3 points), then frame 2 looping.
  EXPECT_EQ(play(dac, 0.0075), (std::vector<std::uint16_t>{1, 1, 1, 2, 2, 2, 2}));
  EXPECT_TRUE(ready(dac));
  // Start immediately: replaces the playing frame at once.
  dac.frame(frame(4, 2, 1000, hx::kFlagStartImmediately));
  EXPECT_EQ(play(dac, 0.002), (std::vector<std::uint16_t>{4, 4}));
  // Single mode: played once, then nothing.
  const std::uint8_t stop[2] = {0x01, 0};
  EXPECT_FALSE(dac.control(stop).has_value());
  EXPECT_FALSE(dac.playing());
  dac.frame(frame(5, 2, 1000, hx::kFlagSingleMode));
  EXPECT_EQ(play(dac, 0.005), (std::vector<std::uint16_t>{5, 5}));
  EXPECT_FALSE(dac.playing());
  EXPECT_EQ(dac.counters().frames_received, 4u);
  EXPECT_EQ(dac.counters().stops, 1u);
}

TEST(HeliosDac, NameVersionAndBadInputCounted) {
  HeliosDac dac("left", 7);
  const std::uint8_t name[2] = {0x05, 0}, version[2] = {0x04, 0}, odd[2] = {0x99, 0};
  EXPECT_EQ(hx::decode_answer(*dac.control(name)).name, "left");
  EXPECT_EQ(hx::decode_answer(*dac.control(version)).firmware, 7u);
  EXPECT_FALSE(dac.control(odd).has_value());
  EXPECT_EQ(dac.counters().bad_controls, 1u);
  const std::vector<std::uint8_t> cut = {1, 2, 3, 4, 5, 6};
  dac.frame(cut);
  EXPECT_EQ(dac.counters().bad_frames, 1u);
  EXPECT_FALSE(dac.playing());
}

}  // namespace
}  // namespace caligo::firmware
