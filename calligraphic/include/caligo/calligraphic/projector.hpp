// The calligraphic projector: how its beam moves, dwells and lights (the [calligraphic] table of a
// display file, docs/calligraphic.md).
//
// Deflection space: x and y in [-1, 1] across the channel (right and up), what the deflection
// amplifiers are driven with; a full-scale move is 2. Screen → deflection is a linear map with a
// radial polynomial correction for the tube's geometry:
//   d = offset + scale · n · (1 + k1 r² + k2 r⁴),   n the channel position in [-1, 1]², r = |n|.
// Energy: a dwell of t seconds at relative beam current I (0..1] gives the eye a time-averaged
// illuminance E = k I t at the field rate (k in lx per unit current per second of dwell).
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "caligo/protocol/intensity_code.hpp"

namespace caligo::calligraphic {

// The intensity code is the protocol's (format 1).
using protocol::IntensityEncoding;
using protocol::kMaxCode;

class ProjectorError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A dwell as the firmware executes it.
struct BeamSetting {
  std::uint8_t current_level = 0;  // index into the projector's current levels
  std::uint32_t dwell_quanta = 0;  // dwell = quanta × quantum
};

struct Deflection {
  double x = 0.0, y = 0.0;
};

struct CalligraphicProjector {
  std::string name;
  double field_budget_s = 2.5e-3;  // calligraphic time per field
  double settle_s = 1.5e-6;        // after every move, before the dwell
  // Slew time by deflection distance: (distance, seconds), distance from 0, both rising.
  std::vector<std::pair<double, double>> slew{{0.0, 0.0},     {0.02, 2.0e-6}, {0.1, 4.5e-6},
                                              {0.5, 10.0e-6}, {2.0, 22.0e-6}, {2.83, 28.0e-6}};
  double dwell_quantum_s = 10e-9;
  double dwell_min_s = 0.2e-6;
  double dwell_max_s = 20e-6;
  // Relative beam currents, rising, the last 1 (the amplifier's levels, through its gamma).
  std::vector<double> current_levels;
  // Spot size by current: (relative current, FWHM in arc-minutes), rising.
  std::vector<std::pair<double, double>> spot{{0.001, 1.0}, {0.1, 1.4}, {1.0, 2.5}};
  int max_points = 4000;
  double illuminance_lx_per_current_second = 1000.0;
  double scale_x = 1.0, scale_y = 1.0, offset_x = 0.0, offset_y = 0.0, k1 = 0.0, k2 = 0.0;

  void validate() const;  // ProjectorError naming the field

  // Seconds to slew a deflection distance (linear in the table, the last slope beyond it).
  [[nodiscard]] double slew_time(double distance) const;
  // The deflection of a channel position n in [-1, 1]²; nullopt when it falls outside the
  // deflection range.
  [[nodiscard]] std::optional<Deflection> deflect(double nx, double ny) const;
  [[nodiscard]] double spot_fwhm_arcmin(double relative_current) const;

  // E = k I t of a setting.
  [[nodiscard]] double energy(const BeamSetting& s) const;
  [[nodiscard]] double dwell_s(const BeamSetting& s) const {
    return s.dwell_quanta * dwell_quantum_s;
  }
  // The smallest and largest energies a dwell can deliver.
  [[nodiscard]] double min_energy() const;
  [[nodiscard]] double max_energy() const;
  // The projector's intensity encoding: code 0 is its smallest energy.
  [[nodiscard]] IntensityEncoding encoding() const { return IntensityEncoding(min_energy()); }
  // The setting that delivers `e` (clamped to the projector's range): among the current levels
  // whose quantised dwell comes within 0.25 % of e, the shortest dwell; if none does, the
  // nearest. What the firmware runs for a code.
  [[nodiscard]] BeamSetting realize(double e) const;
};

// The [calligraphic] table of a display file's text; nullopt when the file has none.
std::optional<CalligraphicProjector> parse_projector(std::string_view display_toml,
                                                     const std::string& source_name);
// The embedded default: a 2.5 ms field, 16 current levels from 1/1000 to 1 (gamma 2.5), dwell
// 0.2–20 µs in 10 ns quanta, k = 1000 lx/(unit current · s).
CalligraphicProjector default_projector();
std::string_view default_projector_toml();

}  // namespace caligo::calligraphic
