#include "caligo/protocol/helios.hpp"

#include <algorithm>
#include <cstdio>

namespace caligo::protocol::helios {
namespace {

std::string hex(unsigned v) {
  char b[8];
  std::snprintf(b, sizeof b, "0x%02x", v);
  return b;
}

}  // namespace

void encode_frame(std::vector<std::uint8_t>& out, std::span<const Point> points,
                  std::uint16_t point_rate, std::uint8_t flags) {
  if (points.size() > kMaxPoints) {
    throw std::invalid_argument("helios: a frame holds at most 4095 points, not " +
                                std::to_string(points.size()));
  }
  if (point_rate < kMinRate) {
    throw std::invalid_argument("helios: point rate " + std::to_string(point_rate) +
                                " below the DAC's 7 points/s");
  }
  out.reserve(out.size() + points.size() * kPointBytes + kTrailerBytes);
  for (const Point& p : points) {
    if (p.x > kMaxCoordinate || p.y > kMaxCoordinate) {
      throw std::invalid_argument("helios: coordinates are 12 bits (0..4095)");
    }
    out.push_back(static_cast<std::uint8_t>(p.x >> 4));
    out.push_back(static_cast<std::uint8_t>(((p.x & 0x0F) << 4) | (p.y >> 8)));
    out.push_back(static_cast<std::uint8_t>(p.y & 0xFF));
    out.push_back(p.r);
    out.push_back(p.g);
    out.push_back(p.b);
    out.push_back(p.i);
  }
  const auto n = static_cast<std::uint16_t>(points.size());
  out.push_back(static_cast<std::uint8_t>(point_rate & 0xFF));
  out.push_back(static_cast<std::uint8_t>(point_rate >> 8));
  out.push_back(static_cast<std::uint8_t>(n & 0xFF));
  out.push_back(static_cast<std::uint8_t>(n >> 8));
  out.push_back(flags);
}

std::array<std::uint8_t, 2> encode_control(Control c, std::uint8_t value) {
  return {static_cast<std::uint8_t>(c), value};
}

Frame decode_frame(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < kTrailerBytes) {
    throw ParseError("frame: " + std::to_string(bytes.size()) +
                     " bytes, shorter than its 5-byte trailer");
  }
  const std::span<const std::uint8_t> t = bytes.last(kTrailerBytes);
  const std::size_t count = static_cast<std::size_t>(t[2] | (t[3] << 8));
  if (count > kMaxPoints)
    throw ParseError("frame: " + std::to_string(count) + " points, at most 4095");
  if (bytes.size() != count * kPointBytes + kTrailerBytes) {
    throw ParseError("frame: " + std::to_string(bytes.size()) + " bytes for " +
                     std::to_string(count) + " points (" +
                     std::to_string(count * kPointBytes + kTrailerBytes) + " expected)");
  }
  Frame f;
  f.point_rate = static_cast<std::uint16_t>(t[0] | (t[1] << 8));
  f.flags = t[4];
  if (f.point_rate < kMinRate) {
    throw ParseError("frame: point rate " + std::to_string(f.point_rate) + " below 7 points/s");
  }
  f.points.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint8_t* b = bytes.data() + k * kPointBytes;
    Point& p = f.points[k];
    p.x = static_cast<std::uint16_t>((b[0] << 4) | (b[1] >> 4));
    p.y = static_cast<std::uint16_t>(((b[1] & 0x0F) << 8) | b[2]);
    p.r = b[3], p.g = b[4], p.b = b[5], p.i = b[6];
  }
  return f;
}

void encode_answer(std::vector<std::uint8_t>& out, const ControlAnswer& a) {
  switch (a.control) {
    case Control::status:
      out.push_back(0x83);
      out.push_back(a.ready ? 1 : 0);
      return;
    case Control::firmware_version:
      out.push_back(0x84);
      for (int k = 0; k < 4; ++k) out.push_back(static_cast<std::uint8_t>(a.firmware >> (8 * k)));
      return;
    case Control::name: {
      out.push_back(0x85);
      const std::size_t n = std::min<std::size_t>(a.name.size(), 31);
      out.insert(out.end(), a.name.begin(), a.name.begin() + static_cast<std::ptrdiff_t>(n));
      out.resize(out.size() + (31 - n), 0);
      return;
    }
    default:
      throw std::invalid_argument("helios: no answer to control " +
                                  hex(static_cast<unsigned>(a.control)));
  }
}

ControlAnswer decode_answer(std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) throw ParseError("answer: empty");
  if (bytes.size() > kControlAnswerBytes) {
    throw ParseError("answer: " + std::to_string(bytes.size()) + " bytes, a packet has at most 32");
  }
  ControlAnswer a;
  const auto need = [&](std::size_t n, const char* what) {
    if (bytes.size() < n) {
      throw ParseError(std::string("answer: ") + what + " in " + std::to_string(bytes.size()) +
                       " bytes, needs " + std::to_string(n));
    }
  };
  switch (bytes[0]) {
    case 0x83:
      need(2, "status");
      a.control = Control::status;
      if (bytes[1] > 1) throw ParseError("answer: status " + hex(bytes[1]) + ", neither 0 nor 1");
      a.ready = bytes[1] == 1;
      return a;
    case 0x84:
      need(5, "firmware version");
      a.control = Control::firmware_version;
      a.firmware = static_cast<std::uint32_t>(bytes[1]) |
                   (static_cast<std::uint32_t>(bytes[2]) << 8) |
                   (static_cast<std::uint32_t>(bytes[3]) << 16) |
                   (static_cast<std::uint32_t>(bytes[4]) << 24);
      return a;
    case 0x85: {
      need(2, "name");
      a.control = Control::name;
      const auto rest = bytes.subspan(1);
      const auto end = std::find(rest.begin(), rest.end(), std::uint8_t{0});
      a.name.assign(rest.begin(), end);
      return a;
    }
    default:
      throw ParseError("answer " + hex(bytes[0]) +
                       ": not status (0x83), firmware version (0x84) or name (0x85)");
  }
}

}  // namespace caligo::protocol::helios
