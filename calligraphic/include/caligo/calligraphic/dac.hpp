// A laser DAC as the calligraphic projector (the [dac] table of a display file, docs/dac.md):
// the beam is a galvanometer scanner pair steered by a stream of points at a fixed point rate,
// each point a position and the lasers' drive for one point period. What a calligraphic field
// becomes on it:
//   - a move: the scanners are sent the target and held there, blanked, for the settle time the
//     step needs (the scanner_settle table, by the larger axis's step: each axis is a galvo);
//   - a dwell: the light's energy as n repeated lit points at the target, n the fewest points
//     that carry it at or below full drive, the drive then E / (n e₁) quantised to the DAC's
//     intensity bits (e₁ the energy of one point at full drive);
//   - the field: padded with blanked points at park (the centre) to point_rate / field_rate
//     points, so it is drawn field_rate times a second; points past that are cut (the lights
//     not drawn, counted, as the projector firmware cuts at its budget);
//   - the blanking delay: the lasers light that long after they are driven, so the drive is sent
//     that many points ahead of the positions (cyclically within the field).
// Energy (time-averaged illuminance at the eye, the calligraphic model's unit): a point at drive
// levels c (0..1 per laser) gives e₁ Σ w_k c_k, with e₁ = peak_illuminance_lx · field_rate /
// point_rate (lit one point period out of every field) and w the lasers' shares of the white's
// luminance (the projector's primaries; a third each without colour, where all three carry the
// same drive). A light of luminance energy E and colour shares g (protocol::WirePoint::gun) runs
// the white-equivalent energy E / s, s = Σ w_k g_k, as the calligraphic beam does.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "caligo/calligraphic/projector.hpp"
#include "caligo/protocol/messages.hpp"

namespace caligo::calligraphic {

struct DacModel {
  std::string name;
  double point_rate_pps = 30000.0;  // the DAC's point clock
  double field_rate_hz = 60.0;      // fields drawn a second (the field is padded to this)
  int intensity_bits = 16;          // per laser: 16 on an Ether Dream, 8 on a Helios
  // Illuminance at the eye while a point is lit at full drive (every laser full: the white).
  double peak_illuminance_lx = 1.0;
  // The DAC's coordinate range the deflection's ±1 spans (x, y; negative flips the axis).
  double x_scale = 1.0, y_scale = 1.0;
  // The scanners' settling by step: (step, seconds), from 0, both rising; the step is the larger
  // axis's in the DAC's range, full scale 2 (65534 codes).
  std::vector<std::pair<double, double>> scanner_settle{
      {0.0, 0.0}, {0.01, 33e-6}, {0.1, 100e-6}, {0.5, 250e-6}, {2.0, 600e-6}};
  double blanking_delay_s = 100e-6;  // the lasers light this long after they are driven
  int min_dwell_points = 1;          // lit points a light gets at least

  void validate() const;  // ProjectorError naming the field

  // Points in one field: point_rate / field_rate, rounded.
  [[nodiscard]] std::size_t points_per_field() const;
  // The energy of one point at full drive (e₁ above), lx.
  [[nodiscard]] double point_energy() const {
    return peak_illuminance_lx * field_rate_hz / point_rate_pps;
  }
  [[nodiscard]] std::uint32_t max_level() const { return (1u << intensity_bits) - 1u; }
  // Points the scanners need to settle after a step of `distance` (deflection units).
  [[nodiscard]] std::uint32_t settle_points(double distance) const;
  [[nodiscard]] std::uint32_t blanking_delay_points() const;
};

// One DAC point: position in the DAC's signed 16-bit range, each laser's drive and the
// intensity channel in 16 bits (a DAC of fewer bits: the level q of its bits as q · 65535 /
// (2^bits − 1), so its top bits are q).
struct DacPoint {
  std::int16_t x = 0, y = 0;
  std::uint16_t r = 0, g = 0, b = 0, i = 0;
  friend bool operator==(const DacPoint&, const DacPoint&) = default;
};

// What a field became.
struct DacFieldReport {
  std::size_t lights = 0;         // lit points of the field drawn
  std::size_t cut = 0;            // of the field's lit points, not drawn: past the field's points
  std::size_t lit_points = 0;     // DAC points
  std::size_t settle_points = 0;  // blanked, the scanners settling
  std::size_t pad_points = 0;     // blanked at park, to the field's length
  double field_s = 0.0;           // points / point rate
  // The energy a light gets against its code's: the worst relative error over the lights drawn
  // (the DAC's intensity steps), and the light it is on.
  double worst_energy_error = 0.0;
  std::uint32_t worst_point = 0;  // index in the field
  double energy_lx = 0.0;         // Σ over the lights drawn
};

class DacFieldConverter {
 public:
  // `projector`: the calligraphic model the host builds the field with (its intensity code's
  // scale and its lasers' luminance shares).
  DacFieldConverter(const DacModel& dac, const CalligraphicProjector& projector);

  // The field's wire points (beam order; a blank one is a move) as DAC points, `out` replaced
  // (its memory reused: no allocation once it and the converter have held a field this long).
  // An empty field is the field of park points. One thread at a time (a converter keeps its
  // scratch).
  DacFieldReport convert(std::span<const protocol::WirePoint> field,
                         std::vector<DacPoint>& out) const;

  // The luminance energy a lit DAC point delivers (e₁ Σ w_k c_k), lx.
  [[nodiscard]] double energy(const DacPoint& p) const;
  // The luminance energy of a wire point's code (the calligraphic intensity code), lx.
  [[nodiscard]] double code_energy(std::uint16_t code) const { return encoding_.energy(code); }
  [[nodiscard]] const DacModel& model() const { return dac_; }

 private:
  DacModel dac_;
  IntensityEncoding encoding_;
  std::array<double, 3> weights_;
  std::size_t points_per_field_;
  std::uint32_t delay_points_;
  double e1_;
  std::array<double, 1u << protocol::kExponentBits> code_scale_{};  // E_lsb 2^e by exponent
  static constexpr std::int64_t kReciprocals = 256;
  std::array<double, kReciprocals> reciprocal_{};  // 1 / n
  // Each light of the field being converted (convert's first pass; one thread at a time).
  struct Light {
    DacPoint point;  // lit
    std::uint32_t settle = 0, lit = 0, home = 0;
    double energy = 0.0, delivered = 0.0;
  };
  mutable std::vector<Light> lights_;
  // convert's passes: each light alone into lights_, then the runs laid out in order into `out`.
  void plan_lights(std::span<const protocol::WirePoint> field) const;
  void lay_out(std::span<const protocol::WirePoint> field, std::vector<DacPoint>& out,
               DacFieldReport& rep) const;
  // Settle points by the step's larger axis in DAC codes (0..65535): the table's answer for
  // every step there is, looked up rather than interpolated for each light.
  std::vector<std::uint16_t> settle_by_step_;
};

// The [dac] table of a display file's text; nullopt when the file has none.
std::optional<DacModel> parse_dac_model(std::string_view display_toml,
                                        const std::string& source_name);
// The embedded default (an Ether Dream at 30 000 points/s, 60 fields/s, 16 bits).
DacModel default_dac_model();
std::string_view default_dac_model_toml();

}  // namespace caligo::calligraphic
