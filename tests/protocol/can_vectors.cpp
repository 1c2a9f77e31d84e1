// Prints test vectors of the CAN encoder as JSON — identifier, data bytes and the signal values
// that made them — for tests/protocol/dbc_check.py to decode with a real DBC reader.
#include <cstdio>
#include <string>
#include <vector>

#include "caligo/protocol/can.hpp"

using namespace caligo::protocol;

namespace {

void print(const can_frame& f, const std::string& signals, bool& first) {
  std::printf("%s{\"id\": %u, \"data\": [", first ? "" : ",\n", f.can_id);
  for (int i = 0; i < f.can_dlc; ++i) std::printf("%s%u", i ? ", " : "", f.data[i]);
  std::printf("], \"signals\": {%s}}", signals.c_str());
  first = false;
}

}  // namespace

int main() {
  bool first = true;
  std::printf("[\n");
  for (int mode = 0; mode <= 2; ++mode) {
    for (int step = 1; step <= 5; step += 2) {
      for (int blank = 0; blank <= 1; ++blank) {
        const ControlSignals c{mode, blank == 1, step, static_cast<std::uint8_t>(mode * 77 + step),
                               10 + 997 * step};
        char s[256];
        std::snprintf(s, sizeof s,
                      "\"Mode\": %d, \"Blank\": %d, \"IntensityStep\": %d, \"Sequence\": %d, "
                      "\"WatchdogTimeout\": %d",
                      c.mode, blank, c.intensity_step, c.sequence, c.watchdog_timeout_ms);
        print(encode_control(1, c), s, first);
      }
    }
  }
  for (std::uint32_t t : {0u, 1u, 65535u, 16777215u}) {
    const HeartbeatSignals h{static_cast<std::uint8_t>(t % 251), t};
    char s[128];
    std::snprintf(s, sizeof s, "\"Counter\": %d, \"HostTime\": %u", h.counter, h.host_time_ms);
    print(encode_heartbeat(1, h), s, first);
  }
  for (int k = 0; k < 6; ++k) {
    StatusSignals st;
    st.state = static_cast<ProjectorState>(k % 5);
    st.fault_over_temperature = k & 1, st.fault_deflection = k & 2, st.fault_beam_current = k & 4;
    st.watchdog_blanked = k == 3;
    st.deflection_temp_centi_c = static_cast<std::int16_t>(-32768 + 13107 * k);
    st.supply_temp_centi_c = static_cast<std::int16_t>(4200 - 1500 * k);
    st.fields_drawn = static_cast<std::uint16_t>(12345 * k);
    st.heartbeat_echo = static_cast<std::uint8_t>(40 * k);
    char s[512];
    std::snprintf(s, sizeof s,
                  "\"State\": %d, \"FaultOverTemperature\": %d, \"FaultDeflection\": %d, "
                  "\"FaultBeamCurrent\": %d, \"WatchdogBlanked\": %d, "
                  "\"DeflectionTemperature\": %.2f, \"SupplyTemperature\": %.2f, "
                  "\"FieldsDrawn\": %d, \"HeartbeatEcho\": %d",
                  k % 5, st.fault_over_temperature, st.fault_deflection, st.fault_beam_current,
                  st.watchdog_blanked, st.deflection_temp_centi_c / 100.0,
                  st.supply_temp_centi_c / 100.0, st.fields_drawn, st.heartbeat_echo);
    print(encode_status(1, st), s, first);
  }
  std::printf("\n]\n");
  return 0;
}
