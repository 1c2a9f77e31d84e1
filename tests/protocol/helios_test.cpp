// The Helios codec against bytes written out by hand from the layout (docs/helios.md), and its
// refusals, each named.
#include "caligo/protocol/helios.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace caligo::protocol::helios {
namespace {

std::string error_of(const std::vector<std::uint8_t>& bytes, bool answer) {
  try {
    if (answer) {
      (void)decode_answer(bytes);
    } else {
      (void)decode_frame(bytes);
    }
  } catch (const ParseError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Helios, FrameBytesByHand) {
  // (0x123, 0xABC) r 1 g 2 b 3 i 4; (0xFFF, 0x001) 255 0 128 9; 30000 points/s = 0x7530; flags
  // start immediately (bit 1).
  const std::vector<Point> pts = {{0x123, 0xABC, 1, 2, 3, 4}, {0xFFF, 0x001, 255, 0, 128, 9}};
  std::vector<std::uint8_t> out;
  encode_frame(out, pts, 30000, kFlagStartImmediately);
  const std::vector<std::uint8_t> want = {0x12, 0x3A, 0xBC, 1, 2,    3,    4, 0xFF, 0xF0, 0x01,
                                          255,  0,    128,  9, 0x30, 0x75, 2, 0,    0x02};
  EXPECT_EQ(out, want);
  const Frame f = decode_frame(out);
  EXPECT_EQ(f.points, pts);
  EXPECT_EQ(f.point_rate, 30000);
  EXPECT_EQ(f.flags, kFlagStartImmediately);
  EXPECT_EQ(encode_control(Control::status), (std::array<std::uint8_t, 2>{0x03, 0}));
  EXPECT_EQ(encode_control(Control::shutter, 1), (std::array<std::uint8_t, 2>{0x02, 1}));
}

TEST(Helios, FramesRefusedWithTheReason) {
  std::vector<std::uint8_t> out;
  EXPECT_THROW(encode_frame(out, std::vector<Point>(4096), 1000), std::invalid_argument);
  EXPECT_THROW(encode_frame(out, std::vector<Point>{{4096, 0}}, 1000), std::invalid_argument);
  EXPECT_THROW(encode_frame(out, std::vector<Point>(1), 6), std::invalid_argument);
  EXPECT_NE(error_of({1, 2, 3}, false).find("shorter than its 5-byte trailer"), std::string::npos);
  // The trailer says 2 points; 7 bytes of points are there.
  EXPECT_NE(error_of({0, 0, 0, 0, 0, 0, 0, 0xE8, 0x03, 2, 0, 0}, false)
                .find("12 bytes for 2 points (19 expected)"),
            std::string::npos);
  EXPECT_NE(error_of({0xE8, 0x03, 0x00, 0x10, 0}, false).find("4096 points, at most 4095"),
            std::string::npos);
  EXPECT_NE(error_of({6, 0, 0, 0, 0}, false).find("point rate 6 below 7"), std::string::npos);
}

ControlAnswer answer(std::vector<std::uint8_t> bytes) {
  return decode_answer(bytes);
}

TEST(Helios, AnswersByHandAndTheirRefusals) {
  const ControlAnswer s = answer({0x83, 1});
  EXPECT_EQ(s.control, Control::status);
  EXPECT_TRUE(s.ready);
  EXPECT_FALSE(answer({0x83, 0, 0, 0}).ready);  // a longer packet: the rest not read
  EXPECT_EQ(answer({0x84, 0x06, 0x01, 0, 0}).firmware, 0x106u);
  std::vector<std::uint8_t> name = {0x85, 'l', 'e', 'f', 't', 0, 'x'};
  EXPECT_EQ(decode_answer(name).name, "left");
  std::vector<std::uint8_t> out;
  encode_answer(out, {Control::name, false, 0, "left"});
  ASSERT_EQ(out.size(), 32u);
  EXPECT_EQ(decode_answer(out).name, "left");
  EXPECT_NE(error_of({}, true).find("empty"), std::string::npos);
  EXPECT_NE(error_of({0x42, 1}, true).find("answer 0x42: not status (0x83)"), std::string::npos);
  EXPECT_NE(error_of({0x83, 2}, true).find("status 0x02, neither 0 nor 1"), std::string::npos);
  EXPECT_NE(error_of({0x84, 1, 2}, true).find("firmware version in 3 bytes, needs 5"),
            std::string::npos);
  EXPECT_NE(error_of(std::vector<std::uint8_t>(33, 0x83), true).find("at most 32"),
            std::string::npos);
}

}  // namespace
}  // namespace caligo::protocol::helios
