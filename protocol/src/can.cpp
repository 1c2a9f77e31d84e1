#include "caligo/protocol/can.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

namespace caligo::protocol {
namespace {

void check(bool ok, const char* what) {
  if (!ok) throw CanError(std::string("CAN: ") + what);
}

can_frame frame(canid_t base, int node, std::uint8_t dlc) {
  check(node >= 1 && node <= 15, "node id must lie in 1..15");
  can_frame f;
  std::memset(&f, 0, sizeof f);
  f.can_id = base + static_cast<canid_t>(node);
  f.can_dlc = dlc;
  return f;
}

void put16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v), p[1] = static_cast<std::uint8_t>(v >> 8);
}
std::uint16_t get16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}

}  // namespace

can_frame encode_control(int node, const ControlSignals& s) {
  check(s.mode >= 0 && s.mode <= 2, "Mode must lie in 0..2");
  check(s.intensity_step >= 1 && s.intensity_step <= 5, "IntensityStep must lie in 1..5");
  check(s.watchdog_timeout_ms >= 10 && s.watchdog_timeout_ms <= 10000,
        "WatchdogTimeout must lie in 10..10000 ms");
  can_frame f = frame(kControlBase, node, 4);
  f.data[0] = static_cast<std::uint8_t>(s.mode | (s.blank ? 1 << 2 : 0) | (s.intensity_step << 3));
  f.data[1] = s.sequence;
  put16(f.data + 2, static_cast<std::uint16_t>(s.watchdog_timeout_ms));
  return f;
}

can_frame encode_heartbeat(int node, const HeartbeatSignals& s) {
  check(s.host_time_ms < (1u << 24), "HostTime must lie in 0..16777215 ms");
  can_frame f = frame(kHeartbeatBase, node, 4);
  f.data[0] = s.counter;
  f.data[1] = static_cast<std::uint8_t>(s.host_time_ms);
  f.data[2] = static_cast<std::uint8_t>(s.host_time_ms >> 8);
  f.data[3] = static_cast<std::uint8_t>(s.host_time_ms >> 16);
  return f;
}

can_frame encode_status(int node, const StatusSignals& s) {
  check(static_cast<int>(s.state) <= 4, "State must lie in 0..4");
  can_frame f = frame(kStatusBase, node, 8);
  f.data[0] = static_cast<std::uint8_t>(
      static_cast<int>(s.state) | (s.fault_over_temperature ? 1 << 3 : 0) |
      (s.fault_deflection ? 1 << 4 : 0) | (s.fault_beam_current ? 1 << 5 : 0) |
      (s.watchdog_blanked ? 1 << 6 : 0));
  put16(f.data + 1, static_cast<std::uint16_t>(s.deflection_temp_centi_c));
  put16(f.data + 3, static_cast<std::uint16_t>(s.supply_temp_centi_c));
  put16(f.data + 5, s.fields_drawn);
  f.data[7] = s.heartbeat_echo;
  return f;
}

const char* decode_can(const can_frame& f, DecodedCan& d) noexcept {
  if ((f.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) != 0) {
    return "not a standard data frame (extended, remote or error frame)";
  }
  const canid_t id = f.can_id & CAN_SFF_MASK;
  const canid_t base = id & ~0x7fu;
  d = DecodedCan{};
  d.node = static_cast<int>(id & 0x7f);
  if (d.node < 1 || d.node > 15) return "node id outside 1..15";
  if (base == kControlBase) {
    if (f.can_dlc != 4) return "PROJ_CONTROL must carry 4 bytes";
    d.kind = CanMessage::control;
    d.control.mode = f.data[0] & 3;
    d.control.blank = (f.data[0] >> 2) & 1;
    d.control.intensity_step = (f.data[0] >> 3) & 7;
    if ((f.data[0] >> 6) != 0) return "PROJ_CONTROL: unused bits set";
    d.control.sequence = f.data[1];
    d.control.watchdog_timeout_ms = get16(f.data + 2);
    if (d.control.mode > 2) return "Mode outside 0..2";
    if (d.control.intensity_step < 1 || d.control.intensity_step > 5) {
      return "IntensityStep outside 1..5";
    }
    if (d.control.watchdog_timeout_ms < 10 || d.control.watchdog_timeout_ms > 10000) {
      return "WatchdogTimeout outside 10..10000 ms";
    }
  } else if (base == kHeartbeatBase) {
    if (f.can_dlc != 4) return "PROJ_HEARTBEAT must carry 4 bytes";
    d.kind = CanMessage::heartbeat;
    d.heartbeat.counter = f.data[0];
    d.heartbeat.host_time_ms =
        static_cast<std::uint32_t>(f.data[1] | (f.data[2] << 8) | (f.data[3] << 16));
  } else if (base == kStatusBase) {
    if (f.can_dlc != 8) return "PROJ_STATUS must carry 8 bytes";
    d.kind = CanMessage::status;
    const int state = f.data[0] & 7;
    if (state > 4) return "State outside 0..4";
    if ((f.data[0] >> 7) != 0) return "PROJ_STATUS: unused bit set";
    d.status.state = static_cast<ProjectorState>(state);
    d.status.fault_over_temperature = (f.data[0] >> 3) & 1;
    d.status.fault_deflection = (f.data[0] >> 4) & 1;
    d.status.fault_beam_current = (f.data[0] >> 5) & 1;
    d.status.watchdog_blanked = (f.data[0] >> 6) & 1;
    d.status.deflection_temp_centi_c = static_cast<std::int16_t>(get16(f.data + 1));
    d.status.supply_temp_centi_c = static_cast<std::int16_t>(get16(f.data + 3));
    d.status.fields_drawn = get16(f.data + 5);
    d.status.heartbeat_echo = f.data[7];
  } else {
    return "identifier not part of the control plane";
  }
  return nullptr;
}

DecodedCan decode_can(const can_frame& f) {
  DecodedCan d;
  if (const char* why = decode_can(f, d)) {
    throw CanError("CAN: identifier " + std::to_string(f.can_id & CAN_SFF_MASK) + ": " + why);
  }
  return d;
}

void write_candump_line(std::ostream& out, double time_s, const std::string& interface,
                        const can_frame& f) {
  check(std::isfinite(time_s) && time_s >= 0.0, "log time must be finite and >= 0");
  check(f.can_dlc <= 8, "classic CAN carries at most 8 bytes");
  const auto whole = static_cast<long long>(std::floor(time_s));
  auto micros = static_cast<long long>(std::llround((time_s - static_cast<double>(whole)) * 1e6));
  long long secs = whole;
  if (micros >= 1000000) secs += 1, micros -= 1000000;
  char head[64];
  std::snprintf(head, sizeof head, "(%lld.%06lld) ", secs, micros);
  out << head << interface << ' ';
  char id[16];
  if (f.can_id & CAN_EFF_FLAG) {
    std::snprintf(id, sizeof id, "%08X", f.can_id & CAN_EFF_MASK);
  } else {
    std::snprintf(id, sizeof id, "%03X", f.can_id & CAN_SFF_MASK);
  }
  out << id << '#';
  for (int i = 0; i < f.can_dlc; ++i) {
    char b[3];
    std::snprintf(b, sizeof b, "%02X", f.data[i]);
    out << b;
  }
  out << '\n';
}

}  // namespace caligo::protocol
