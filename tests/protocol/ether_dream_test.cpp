// The Ether Dream codec against the protocol's byte layout (ether-dream.com/protocol.html),
// written out here by hand: every field little-endian, replies 22 bytes, points 18.
#include "caligo/protocol/ether_dream.hpp"

#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

namespace caligo::protocol::ether_dream {
namespace {

using Bytes = std::vector<std::uint8_t>;

TEST(EtherDream, CommandsAreTheirBytes) {
  Bytes b;
  encode_begin(b, 0, 30000);  // 30 000 = 0x7530
  EXPECT_EQ(b, (Bytes{0x62, 0x00, 0x00, 0x30, 0x75, 0x00, 0x00}));
  b.clear();
  encode_queue_rate(b, 0x01020304);
  EXPECT_EQ(b, (Bytes{0x71, 0x04, 0x03, 0x02, 0x01}));
  b.clear();
  encode_prepare(b);
  encode_stop(b);
  encode_emergency_stop(b);
  encode_clear_emergency_stop(b);
  encode_ping(b);
  EXPECT_EQ(b, (Bytes{0x70, 0x73, 0x00, 0x63, 0x3F}));
  b.clear();
  Point p;
  p.control = kRateChangeBit;
  p.x = -32768;
  p.y = 32767;
  p.r = 0x1234;
  p.g = 0xFFFF;
  p.b = 1;
  p.i = 0x8000;
  encode_data(b, std::vector<Point>{p});
  EXPECT_EQ(b, (Bytes{0x64, 0x01, 0x00,  // 'd', one point
                      0x00, 0x80, 0x00, 0x80, 0xFF, 0x7F, 0x34, 0x12, 0xFF,
                      0xFF, 0x01, 0x00, 0x00, 0x80, 0x00, 0x00, 0x00, 0x00}));
  EXPECT_THROW(encode_data(b, std::vector<Point>(65536)), std::invalid_argument);
}

TEST(EtherDream, ReplyFieldsByTheirOffsets) {
  // ACK to a ping: protocol 0, light engine ready, playback playing, source 0, flags 0x0001,
  // 0x0001, 0, buffer 1799 points (0x0707), rate 30 000, 123 456 789 points played.
  const Bytes reply{'a',  '?',  0x00, 0x00, 0x02, 0x00, 0x01, 0x00, 0x01, 0x00, 0x00,
                    0x00, 0x07, 0x07, 0x30, 0x75, 0x00, 0x00, 0x15, 0xCD, 0x5B, 0x07};
  const DacResponse r = decode_response(reply);
  EXPECT_EQ(r.response, Response::ack);
  EXPECT_EQ(r.command, '?');
  EXPECT_EQ(r.status.light_engine, LightEngineState::ready);
  EXPECT_EQ(r.status.playback, PlaybackState::playing);
  EXPECT_EQ(r.status.light_engine_flags, 1);
  EXPECT_EQ(r.status.playback_flags, 1);
  EXPECT_EQ(r.status.buffer_fullness, 1799);
  EXPECT_EQ(r.status.point_rate, 30000U);
  EXPECT_EQ(r.status.point_count, 123456789U);
  Bytes again;
  encode_response(again, r);
  EXPECT_EQ(again, reply);
  EXPECT_NO_THROW(check_echo(r, Command::ping));
  EXPECT_THROW(check_echo(r, Command::data), ParseError);
}

TEST(EtherDream, BadRepliesAreNamed) {
  Bytes reply(kResponseBytes, 0);
  reply[0] = 'a';
  const auto message = [](const Bytes& b) {
    try {
      decode_response(b);
    } catch (const ParseError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message(Bytes(reply.begin(), reply.end() - 1)), "reply: 21 bytes, a reply has 22");
  Bytes garbage = reply;
  garbage[0] = 'x';
  EXPECT_EQ(message(garbage), "reply: response 'x' is none of 'a', 'F', 'I', '!'");
  Bytes state = reply;
  state[4] = 7;  // playback state
  EXPECT_EQ(message(state), "status: playback state 7 is none of 0..2");
  try {
    DacResponse r;
    r.command = 'b';
    check_echo(r, Command::data);
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_STREQ(e.what(), "the DAC answered 'b' to 'd'");
  }
}

TEST(EtherDream, BroadcastRoundTrips) {
  Broadcast b;
  b.mac = {0x00, 0x04, 0xA3, 0x12, 0x34, 0x56};
  b.hardware_revision = 2;
  b.software_revision = 3;
  b.buffer_capacity = 1800;
  b.max_point_rate = 100000;
  b.status.playback = PlaybackState::prepared;
  Bytes bytes;
  encode_broadcast(bytes, b);
  ASSERT_EQ(bytes.size(), kBroadcastBytes);
  EXPECT_EQ(bytes[10], 0x08);  // 1800 = 0x0708 at offset 10
  EXPECT_EQ(bytes[11], 0x07);
  EXPECT_EQ(decode_broadcast(bytes), b);
  bytes.pop_back();
  EXPECT_THROW(decode_broadcast(bytes), ParseError);
}

TEST(EtherDream, TheDacParsesItsStreamACommandAtATime) {
  Bytes stream;
  encode_prepare(stream);
  encode_begin(stream, 100, 30000);
  std::vector<Point> points(3);
  points[1].x = -5;
  points[2].i = 65535;
  encode_data(stream, points);
  stream.push_back(0xFF);  // the other emergency stop byte
  stream.push_back('z');
  std::span<const std::uint8_t> rest(stream);
  // Each command whole; a short prefix of one asks for more.
  ParsedCommand c = parse_command(rest.first(0));
  EXPECT_EQ(c.status, ParseStatus::need_more);
  c = parse_command(rest);
  ASSERT_EQ(c.status, ParseStatus::complete);
  EXPECT_EQ(c.command, Command::prepare);
  rest = rest.subspan(c.consumed);
  EXPECT_EQ(parse_command(rest.first(6)).status, ParseStatus::need_more);
  c = parse_command(rest);
  ASSERT_EQ(c.status, ParseStatus::complete);
  EXPECT_EQ(c.command, Command::begin);
  EXPECT_EQ(c.low_water_mark, 100);
  EXPECT_EQ(c.point_rate, 30000U);
  rest = rest.subspan(c.consumed);
  EXPECT_EQ(parse_command(rest.first(3 + 2 * 18)).status, ParseStatus::need_more);
  c = parse_command(rest);
  ASSERT_EQ(c.status, ParseStatus::complete);
  EXPECT_EQ(c.command, Command::data);
  ASSERT_EQ(c.point_count, 3);
  EXPECT_EQ(decode_point(c.points.subspan<18, kPointBytes>()), points[1]);
  EXPECT_EQ(decode_point(c.points.subspan<36, kPointBytes>()), points[2]);
  rest = rest.subspan(c.consumed);
  c = parse_command(rest);
  EXPECT_EQ(c.command, Command::emergency_stop);
  rest = rest.subspan(c.consumed);
  c = parse_command(rest);
  EXPECT_EQ(c.status, ParseStatus::invalid);
  EXPECT_EQ(c.error, "command 'z' is not one the DAC knows");
}

}  // namespace
}  // namespace caligo::protocol::ether_dream
