// The CAN control plane (protocol/caligo.dbc): the projector's control, heartbeat and status
// signals in standard 11-bit frames, and candump logs of the traffic.
//
// Identifiers: base + node id (1..15). All signals little-endian (Intel byte order), packed as
// the DBC file lays them out; encode and decode check every signal's range.
#pragma once

#include <linux/can.h>

#include <cstdint>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>

namespace caligo::protocol {

inline constexpr canid_t kControlBase = 0x100, kHeartbeatBase = 0x180, kStatusBase = 0x200;

class CanError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ControlSignals {
  int mode = 1;  // 0 off, 1 calligraphic, 2 test pattern
  bool blank = false;
  int intensity_step = 5;  // 1..5
  std::uint8_t sequence = 0;
  int watchdog_timeout_ms = 100;  // 10..10000
  friend bool operator==(const ControlSignals&, const ControlSignals&) = default;
};

struct HeartbeatSignals {
  std::uint8_t counter = 0;
  std::uint32_t host_time_ms = 0;  // modulo 2^24
  friend bool operator==(const HeartbeatSignals&, const HeartbeatSignals&) = default;
};

enum class ProjectorState : std::uint8_t {
  starting = 0,
  idle = 1,
  drawing = 2,
  blanked = 3,
  fault = 4
};

struct StatusSignals {
  ProjectorState state = ProjectorState::idle;
  bool fault_over_temperature = false, fault_deflection = false, fault_beam_current = false;
  bool watchdog_blanked = false;
  std::int16_t deflection_temp_centi_c = 0, supply_temp_centi_c = 0;  // 0.01 °C
  std::uint16_t fields_drawn = 0;                                     // modulo 2^16
  std::uint8_t heartbeat_echo = 0;
  friend bool operator==(const StatusSignals&, const StatusSignals&) = default;
};

// Encoders: CanError for a node outside 1..15 or a signal outside its range.
can_frame encode_control(int node, const ControlSignals& s);
can_frame encode_heartbeat(int node, const HeartbeatSignals& s);
can_frame encode_status(int node, const StatusSignals& s);

// What a received frame is. Decoding checks the identifier form (standard, not RTR or error),
// the length, the ranges and that unused bits are 0; CanError names what is wrong.
enum class CanMessage { control, heartbeat, status };
struct DecodedCan {
  CanMessage kind;
  int node;
  ControlSignals control;
  HeartbeatSignals heartbeat;
  StatusSignals status;
};
DecodedCan decode_can(const can_frame& f);
// The same without exceptions or allocation (for firmware): nullptr when decoded into `out`,
// else what is wrong.
const char* decode_can(const can_frame& f, DecodedCan& out) noexcept;

// candump's log format, one frame a line: "(seconds.micros) interface id#data" — what can-utils'
// log2long, canplayer and log2asc read.
void write_candump_line(std::ostream& out, double time_s, const std::string& interface,
                        const can_frame& f);

}  // namespace caligo::protocol
