// An aircraft file either loads — and then is written out, read back as the same geometry and
// written again as the same bytes, and places the aircraft on the glide slope or is refused for
// geometry without a segment — or is refused with AircraftError; nothing else may happen.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

#include "caligo/core/approach.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const caligo::Scene scene = caligo::default_scene();
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const caligo::AircraftGeometry a = caligo::parse_aircraft(text, "fuzz.toml");
    const std::string written = caligo::aircraft_toml(a);
    const caligo::AircraftGeometry b = [&] {
      try {
        return caligo::parse_aircraft(written, "again");
      } catch (const caligo::AircraftError&) {
        std::abort();  // what the writer wrote must read back
      }
    }();
    if (caligo::aircraft_toml(b) != written || b.name != a.name ||
        b.eye.forward_m != a.eye.forward_m || b.eye.up_m != a.eye.up_m ||
        b.glide_slope_antenna.forward_m != a.glide_slope_antenna.forward_m ||
        b.glide_slope_antenna.up_m != a.glide_slope_antenna.up_m ||
        b.approach_pitch_deg != a.approach_pitch_deg || b.cutoff_deg != a.cutoff_deg) {
      std::abort();
    }
    try {
      const caligo::ApproachPosition p =
          caligo::approach_position(scene.runway_ends[0], a, caligo::feet(100.0));
      if (!std::isfinite(p.eye.up_m) || !(p.near_ahead_m > 0.0)) std::abort();
    } catch (const std::invalid_argument&) {
    }
  } catch (const caligo::AircraftError&) {
  }
  return 0;
}
