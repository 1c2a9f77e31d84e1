#include "caligo/protocol/ether_dream.hpp"

#include <cstdio>

namespace caligo::protocol::ether_dream {
namespace {

void put16(std::vector<std::uint8_t>& out, std::uint16_t v) {
  out.push_back(static_cast<std::uint8_t>(v & 0xFFU));
  out.push_back(static_cast<std::uint8_t>(v >> 8));
}
void put32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<std::uint8_t>((v >> (8 * k)) & 0xFFU));
}
std::uint16_t get16(std::span<const std::uint8_t> b, std::size_t at) {
  return static_cast<std::uint16_t>(b[at] | (b[at + 1] << 8));
}
std::uint32_t get32(std::span<const std::uint8_t> b, std::size_t at) {
  return static_cast<std::uint32_t>(b[at]) | (static_cast<std::uint32_t>(b[at + 1]) << 8) |
         (static_cast<std::uint32_t>(b[at + 2]) << 16) |
         (static_cast<std::uint32_t>(b[at + 3]) << 24);
}

std::string byte_name(std::uint8_t b) {
  char buf[16];
  if (b >= 0x20 && b < 0x7F)
    std::snprintf(buf, sizeof buf, "'%c'", static_cast<char>(b));
  else
    std::snprintf(buf, sizeof buf, "0x%02x", static_cast<unsigned>(b));
  return buf;
}

void put_status(std::vector<std::uint8_t>& out, const DacStatus& s) {
  out.push_back(s.protocol);
  out.push_back(static_cast<std::uint8_t>(s.light_engine));
  out.push_back(static_cast<std::uint8_t>(s.playback));
  out.push_back(s.source);
  put16(out, s.light_engine_flags);
  put16(out, s.playback_flags);
  put16(out, s.source_flags);
  put16(out, s.buffer_fullness);
  put32(out, s.point_rate);
  put32(out, s.point_count);
}

DacStatus get_status(std::span<const std::uint8_t> b) {
  DacStatus s;
  s.protocol = b[0];
  if (b[1] > 3)
    throw ParseError("status: light engine state " + std::to_string(b[1]) + " is none of 0..3");
  if (b[2] > 2)
    throw ParseError("status: playback state " + std::to_string(b[2]) + " is none of 0..2");
  s.light_engine = static_cast<LightEngineState>(b[1]);
  s.playback = static_cast<PlaybackState>(b[2]);
  s.source = b[3];
  s.light_engine_flags = get16(b, 4);
  s.playback_flags = get16(b, 6);
  s.source_flags = get16(b, 8);
  s.buffer_fullness = get16(b, 10);
  s.point_rate = get32(b, 12);
  s.point_count = get32(b, 16);
  return s;
}

}  // namespace

void encode_prepare(std::vector<std::uint8_t>& out) {
  out.push_back('p');
}

void encode_begin(std::vector<std::uint8_t>& out, std::uint16_t low_water_mark,
                  std::uint32_t point_rate) {
  out.push_back('b');
  put16(out, low_water_mark);
  put32(out, point_rate);
}

void encode_queue_rate(std::vector<std::uint8_t>& out, std::uint32_t point_rate) {
  out.push_back('q');
  put32(out, point_rate);
}

void encode_point(std::vector<std::uint8_t>& out, const Point& p) {
  put16(out, p.control);
  put16(out, static_cast<std::uint16_t>(p.x));
  put16(out, static_cast<std::uint16_t>(p.y));
  for (const std::uint16_t v : {p.r, p.g, p.b, p.i, p.u1, p.u2}) put16(out, v);
}

void encode_data(std::vector<std::uint8_t>& out, std::span<const Point> points) {
  if (points.size() > 0xFFFF) {
    throw std::invalid_argument("ether dream: a data command holds at most 65535 points");
  }
  out.reserve(out.size() + kDataHeaderBytes + points.size() * kPointBytes);
  out.push_back('d');
  put16(out, static_cast<std::uint16_t>(points.size()));
  for (const Point& p : points) encode_point(out, p);
}

void encode_stop(std::vector<std::uint8_t>& out) {
  out.push_back('s');
}
void encode_emergency_stop(std::vector<std::uint8_t>& out) {
  out.push_back(0x00);
}
void encode_clear_emergency_stop(std::vector<std::uint8_t>& out) {
  out.push_back('c');
}
void encode_ping(std::vector<std::uint8_t>& out) {
  out.push_back('?');
}

void encode_response(std::vector<std::uint8_t>& out, const DacResponse& r) {
  out.push_back(static_cast<std::uint8_t>(r.response));
  out.push_back(r.command);
  put_status(out, r.status);
}

void encode_broadcast(std::vector<std::uint8_t>& out, const Broadcast& b) {
  out.insert(out.end(), b.mac.begin(), b.mac.end());
  put16(out, b.hardware_revision);
  put16(out, b.software_revision);
  put16(out, b.buffer_capacity);
  put32(out, b.max_point_rate);
  put_status(out, b.status);
}

DacResponse decode_response(std::span<const std::uint8_t> bytes) {
  if (bytes.size() != kResponseBytes) {
    throw ParseError("reply: " + std::to_string(bytes.size()) + " bytes, a reply has " +
                     std::to_string(kResponseBytes));
  }
  DacResponse r;
  switch (bytes[0]) {
    case 'a':
    case 'F':
    case 'I':
    case '!':
      r.response = static_cast<Response>(bytes[0]);
      break;
    default:
      throw ParseError("reply: response " + byte_name(bytes[0]) + " is none of 'a', 'F', 'I', '!'");
  }
  r.command = bytes[1];
  r.status = get_status(bytes.subspan(2));
  return r;
}

Broadcast decode_broadcast(std::span<const std::uint8_t> bytes) {
  if (bytes.size() != kBroadcastBytes) {
    throw ParseError("broadcast: " + std::to_string(bytes.size()) + " bytes, a broadcast has " +
                     std::to_string(kBroadcastBytes));
  }
  Broadcast b;
  for (std::size_t k = 0; k < 6; ++k) b.mac[k] = bytes[k];
  b.hardware_revision = get16(bytes, 6);
  b.software_revision = get16(bytes, 8);
  b.buffer_capacity = get16(bytes, 10);
  b.max_point_rate = get32(bytes, 12);
  b.status = get_status(bytes.subspan(16));
  return b;
}

void check_echo(const DacResponse& r, Command sent) {
  const auto want = static_cast<std::uint8_t>(sent);
  // The DAC may echo either emergency-stop byte.
  const bool estop = sent == Command::emergency_stop && (r.command == 0x00 || r.command == 0xFF);
  if (r.command != want && !estop) {
    throw ParseError("the DAC answered " + byte_name(r.command) + " to " + byte_name(want));
  }
}

Point decode_point(std::span<const std::uint8_t, kPointBytes> b) {
  Point p;
  p.control = get16(b, 0);
  p.x = static_cast<std::int16_t>(get16(b, 2));
  p.y = static_cast<std::int16_t>(get16(b, 4));
  p.r = get16(b, 6);
  p.g = get16(b, 8);
  p.b = get16(b, 10);
  p.i = get16(b, 12);
  p.u1 = get16(b, 14);
  p.u2 = get16(b, 16);
  return p;
}

ParsedCommand parse_command(std::span<const std::uint8_t> stream) {
  ParsedCommand c;
  if (stream.empty()) return c;  // need_more
  const std::uint8_t first = stream[0];
  const auto need = [&](std::size_t n) {
    if (stream.size() < n) return false;
    c.status = ParseStatus::complete;
    c.consumed = n;
    return true;
  };
  switch (first) {
    case 'p':
    case 's':
    case 'c':
    case '?':
    case 0x00:
    case 0xFF:
      c.command = first == 0xFF ? Command::emergency_stop : static_cast<Command>(first);
      need(1);
      return c;
    case 'b':
      c.command = Command::begin;
      if (need(kBeginBytes)) {
        c.low_water_mark = get16(stream, 1);
        c.point_rate = get32(stream, 3);
      }
      return c;
    case 'q':
      c.command = Command::queue_rate;
      if (need(kQueueRateBytes)) c.point_rate = get32(stream, 1);
      return c;
    case 'd': {
      c.command = Command::data;
      if (stream.size() < kDataHeaderBytes) return c;
      const std::uint16_t n = get16(stream, 1);
      const std::size_t total = kDataHeaderBytes + std::size_t{n} * kPointBytes;
      if (need(total)) {
        c.point_count = n;
        c.points = stream.subspan(kDataHeaderBytes, std::size_t{n} * kPointBytes);
      }
      return c;
    }
    default:
      c.status = ParseStatus::invalid;
      c.consumed = 1;
      c.error = "command " + byte_name(first) + " is not one the DAC knows";
      return c;
  }
}

}  // namespace caligo::protocol::ether_dream
