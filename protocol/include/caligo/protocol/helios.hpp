// The Helios laser DAC's USB interface (docs/helios.md; the maker's open SDK and firmware,
// github.com/Grix/helios_dac): a vendor-specific interface 0 (alternate setting 1) with
//   bulk OUT 0x02       a frame: count × 7-byte points, then its point rate u16, count u16 and
//                       flags u8 (little-endian), one transfer;
//   interrupt OUT 0x06  control commands, 2 bytes (a code, a value);
//   interrupt IN 0x83   their answers: status (0x83, ready), firmware version (0x84, u32),
//                       name (0x85, 31 characters).
// A point: x and y 12 bits each, big-endian packed in 3 bytes (x high 8 | x low 4, y high 4 |
// y low 8), then red, green, blue and intensity, 8 bits each. The DAC is double-buffered: the
// frame it plays loops until the next, buffered behind it, begins; status "ready" says the buffer
// is free for one.
//
// Parsers never read past what they are given: a frame whose length does not match its count, a
// count past 4095, an unknown answer or one of the wrong length is a ParseError naming it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace caligo::protocol::helios {

class ParseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::uint16_t kVendor = 0x1209, kProduct = 0xE500;
inline constexpr unsigned char kBulkOut = 0x02, kBulkIn = 0x81;
inline constexpr unsigned char kInterruptOut = 0x06, kInterruptIn = 0x83;
inline constexpr int kInterface = 0, kAltSetting = 1;
inline constexpr std::size_t kPointBytes = 7, kTrailerBytes = 5;
inline constexpr std::size_t kMaxPoints = 4095;
inline constexpr std::uint16_t kMinRate = 7, kMaxRate = 0xFFFF;
inline constexpr std::uint16_t kMaxCoordinate = 0x0FFF;
inline constexpr std::size_t kControlAnswerBytes = 32;  // an interrupt IN packet's room

// Frame flags (the SDK's): begin at once rather than after the playing frame; play once, not in
// a loop.
inline constexpr std::uint8_t kFlagStartImmediately = 1u << 1;
inline constexpr std::uint8_t kFlagSingleMode = 1u << 2;

struct Point {
  std::uint16_t x = 0, y = 0;  // 0..4095, (0, 0) bottom left
  std::uint8_t r = 0, g = 0, b = 0, i = 0;
  bool operator==(const Point&) const = default;
};

struct Frame {
  std::vector<Point> points;
  std::uint16_t point_rate = 0;
  std::uint8_t flags = 0;
  bool operator==(const Frame&) const = default;
};

enum class Control : std::uint8_t {
  stop = 0x01,
  shutter = 0x02,
  status = 0x03,
  firmware_version = 0x04,
  name = 0x05,
  sdk_version = 0x07,
};

struct ControlAnswer {
  Control control = Control::status;
  bool ready = false;          // status
  std::uint32_t firmware = 0;  // firmware_version
  std::string name;            // name (up to 31 characters)
};

// --- host → DAC ----------------------------------------------------------------------------------
// std::invalid_argument for more than kMaxPoints points, a coordinate past 4095 or a rate
// outside kMinRate..kMaxRate.
void encode_frame(std::vector<std::uint8_t>& out, std::span<const Point> points,
                  std::uint16_t point_rate, std::uint8_t flags = 0);
std::array<std::uint8_t, 2> encode_control(Control c, std::uint8_t value = 0);

// --- DAC → host (and the DAC's own parsing of what the host sent) --------------------------------
Frame decode_frame(std::span<const std::uint8_t> bytes);
void encode_answer(std::vector<std::uint8_t>& out, const ControlAnswer& a);
// One interrupt IN packet (at most kControlAnswerBytes): a status (at least 2 bytes), firmware
// version (5) or name (2..32, to its NUL) answer; the rest of the packet is not read.
ControlAnswer decode_answer(std::span<const std::uint8_t> bytes);

}  // namespace caligo::protocol::helios
