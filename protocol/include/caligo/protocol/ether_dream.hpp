// The Ether Dream laser DAC's network protocol (ether-dream.com/protocol.html;
// docs/ether-dream.md): the host's commands, the DAC's 22-byte replies and its UDP status
// broadcasts, byte for byte, in both directions (the host back end and the emulated DAC share
// them). All fields little-endian.
//
// Parsers never read past what they are given: a reply or broadcast of the wrong length, an
// unknown response or command byte, a state out of range is a ParseError naming it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace caligo::protocol::ether_dream {

class ParseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::uint16_t kTcpPort = 7765;
inline constexpr std::uint16_t kBroadcastPort = 7654;
inline constexpr std::size_t kStatusBytes = 20;
inline constexpr std::size_t kResponseBytes = 22;
inline constexpr std::size_t kPointBytes = 18;
inline constexpr std::size_t kBroadcastBytes = 36;
inline constexpr std::size_t kBeginBytes = 7, kQueueRateBytes = 5, kDataHeaderBytes = 3;

enum class LightEngineState : std::uint8_t {
  ready = 0,
  warmup = 1,
  cooldown = 2,
  emergency_stop = 3
};
enum class PlaybackState : std::uint8_t { idle = 0, prepared = 1, playing = 2 };

// The DAC's state, in every reply and broadcast.
struct DacStatus {
  std::uint8_t protocol = 0;
  LightEngineState light_engine = LightEngineState::ready;
  PlaybackState playback = PlaybackState::idle;
  std::uint8_t source = 0;  // 0 network stream, 1 ILDA from SD card, 2 internal
  std::uint16_t light_engine_flags = 0;
  std::uint16_t playback_flags = 0;  // bit 0 shutter open, 1 underflowed, 2 emergency stop
  std::uint16_t source_flags = 0;
  std::uint16_t buffer_fullness = 0;  // points in the DAC's buffer
  std::uint32_t point_rate = 0;       // points a second now played
  std::uint32_t point_count = 0;      // points played since the stream began
  bool operator==(const DacStatus&) const = default;
};

// Host → DAC commands, by their first byte.
enum class Command : std::uint8_t {
  prepare = 'p',
  begin = 'b',
  queue_rate = 'q',
  data = 'd',
  stop = 's',
  emergency_stop = 0x00,  // 0xFF is taken as the same
  clear_emergency_stop = 'c',
  ping = '?',
};

enum class Response : std::uint8_t {
  ack = 'a',
  nak_full = 'F',     // more points than the buffer has room for
  nak_invalid = 'I',  // the command cannot be done in this state, or is not one
  nak_stop = '!',     // an emergency stop condition holds
};

struct DacResponse {
  Response response = Response::ack;
  std::uint8_t command = 0;  // the command answered (its first byte)
  DacStatus status;
  bool operator==(const DacResponse&) const = default;
};

// One point: x, y signed full scale; colour and intensity 16 bits each (the DAC uses the high
// bits it has). Control bit 15: take the next queued point rate from this point on.
struct Point {
  std::uint16_t control = 0;
  std::int16_t x = 0, y = 0;
  std::uint16_t r = 0, g = 0, b = 0, i = 0, u1 = 0, u2 = 0;
  bool operator==(const Point&) const = default;
};
inline constexpr std::uint16_t kRateChangeBit = 0x8000;

// The DAC's UDP broadcast, once a second.
struct Broadcast {
  std::array<std::uint8_t, 6> mac{};
  std::uint16_t hardware_revision = 0, software_revision = 0;
  std::uint16_t buffer_capacity = 0;  // points
  std::uint32_t max_point_rate = 0;
  DacStatus status;
  bool operator==(const Broadcast&) const = default;
};

// --- Host → DAC ---------------------------------------------------------------------------------
void encode_prepare(std::vector<std::uint8_t>& out);
void encode_begin(std::vector<std::uint8_t>& out, std::uint16_t low_water_mark,
                  std::uint32_t point_rate);
void encode_queue_rate(std::vector<std::uint8_t>& out, std::uint32_t point_rate);
// std::invalid_argument for more than 65 535 points (the count is 16 bits).
void encode_data(std::vector<std::uint8_t>& out, std::span<const Point> points);
void encode_stop(std::vector<std::uint8_t>& out);
void encode_emergency_stop(std::vector<std::uint8_t>& out);
void encode_clear_emergency_stop(std::vector<std::uint8_t>& out);
void encode_ping(std::vector<std::uint8_t>& out);

// --- DAC → host ---------------------------------------------------------------------------------
void encode_response(std::vector<std::uint8_t>& out, const DacResponse& r);
void encode_broadcast(std::vector<std::uint8_t>& out, const Broadcast& b);
// Exactly kResponseBytes / kBroadcastBytes; ParseError naming what is wrong otherwise.
DacResponse decode_response(std::span<const std::uint8_t> bytes);
Broadcast decode_broadcast(std::span<const std::uint8_t> bytes);
// A reply to `sent` that answers another command is the DAC's error (or a lost reply): ParseError
// "the DAC answered 'b' to 'd'".
void check_echo(const DacResponse& r, Command sent);

// --- The DAC's side: commands from the front of the TCP stream ----------------------------------
enum class ParseStatus { complete, need_more, invalid };
struct ParsedCommand {
  ParseStatus status = ParseStatus::need_more;
  std::size_t consumed = 0;  // bytes of the stream the command took (complete only)
  Command command = Command::ping;
  std::uint16_t low_water_mark = 0;      // begin
  std::uint32_t point_rate = 0;          // begin, queue_rate
  std::span<const std::uint8_t> points;  // data: point_count × kPointBytes
  std::uint16_t point_count = 0;
  std::string error;  // invalid: what
};
ParsedCommand parse_command(std::span<const std::uint8_t> stream);
Point decode_point(std::span<const std::uint8_t, kPointBytes> bytes);
void encode_point(std::vector<std::uint8_t>& out, const Point& p);

}  // namespace caligo::protocol::ether_dream
