// Physical quantities with their unit in the type, and the conversions that happen at the edges.
//
// Inside caligo every quantity is SI: metres, candela, lux, cd/m², 1/m, steradians, radians.
// Feet, foot-lamberts and arc-minutes appear only where text enters or leaves (command line,
// files, reports), through the named conversions below. A Quantity<Tag> adds and compares only
// with its own kind, so a luminance cannot be passed where an illuminance is expected.
#pragma once

#include <compare>
#include <stdexcept>
#include <string>
#include <string_view>

namespace caligo {

template <class Tag>
class Quantity {
 public:
  constexpr Quantity() = default;
  constexpr explicit Quantity(double value) : value_(value) {}

  // The number in the SI unit of this kind (metres, cd, lx, cd/m², 1/m, sr, rad).
  [[nodiscard]] constexpr double value() const { return value_; }

  constexpr Quantity operator+(Quantity o) const { return Quantity(value_ + o.value_); }
  constexpr Quantity operator-(Quantity o) const { return Quantity(value_ - o.value_); }
  constexpr Quantity operator*(double k) const { return Quantity(value_ * k); }
  constexpr Quantity operator/(double k) const { return Quantity(value_ / k); }
  constexpr double operator/(Quantity o) const { return value_ / o.value_; }
  friend constexpr Quantity operator*(double k, Quantity q) { return q * k; }
  constexpr auto operator<=>(const Quantity&) const = default;

 private:
  double value_ = 0.0;
};

struct LengthTag {};
struct IntensityTag {};
struct IlluminanceTag {};
struct LuminanceTag {};
struct ExtinctionTag {};
struct SolidAngleTag {};
struct AngleTag {};

using Metres = Quantity<LengthTag>;           // m
using Candela = Quantity<IntensityTag>;       // cd
using Lux = Quantity<IlluminanceTag>;         // lx = cd·sr/m²
using CandelaPerM2 = Quantity<LuminanceTag>;  // cd/m²
using PerMetre = Quantity<ExtinctionTag>;     // 1/m (atmospheric extinction coefficient sigma)
using Steradians = Quantity<SolidAngleTag>;   // sr
using Radians = Quantity<AngleTag>;           // rad

// Exact or defined conversion factors (NIST SP 811).
inline constexpr double kMetresPerFoot = 0.3048;
inline constexpr double kMetresPerStatuteMile = 1609.344;  // 5280 international feet
inline constexpr double kMetresPerNauticalMile = 1852.0;   // the international nautical mile
inline constexpr double kCdM2PerFootLambert = 3.4262591;   // 1 fL = (1/π) cd/ft²
inline constexpr double kLuxPerFootCandle = 10.763910417;  // 1 fc = 1 lm/ft²
inline constexpr double kPi = 3.14159265358979323846;

constexpr Metres feet(double ft) {
  return Metres(ft * kMetresPerFoot);
}
constexpr double to_feet(Metres m) {
  return m.value() / kMetresPerFoot;
}
constexpr CandelaPerM2 foot_lamberts(double fl) {
  return CandelaPerM2(fl * kCdM2PerFootLambert);
}
constexpr double to_foot_lamberts(CandelaPerM2 b) {
  return b.value() / kCdM2PerFootLambert;
}
// Radians per degree: the one conversion between the degrees of files, CIGI and reports and the
// radians inside (`heading_deg * kDeg`).
inline constexpr double kDeg = kPi / 180.0;
constexpr Radians arc_minutes(double a) {
  return Radians(a * kPi / (180.0 * 60.0));
}
constexpr double to_arc_minutes(Radians r) {
  return r.value() * 180.0 * 60.0 / kPi;
}

// Solid angle of a disc of small angular diameter d: Ω = π/4 d² (small-angle form, as the paper
// uses for its 5 arc-minute light; the exact cone 2π(1 - cos(d/2)) differs by < 1e-7 here).
constexpr Steradians disc_solid_angle(Radians diameter) {
  return Steradians(kPi / 4.0 * diameter.value() * diameter.value());
}

// Raised for text that does not hold the quantity expected: no number, no unit, an unknown
// unit, NaN/Inf, or a value outside its physical range. The message names the expected units.
class UnitError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Parsers for "<number><unit>" with optional spaces between, e.g. "2400ft", "730 m", "8cd/m2",
// "2fL", "10000cd", "8e-7lx", "0.003/m". A number without a unit is refused. Every parser
// refuses NaN and Inf; the ranges are those a physical quantity of that kind can take.
Metres parse_length(std::string_view text);           // m, km, ft; > 0
CandelaPerM2 parse_luminance(std::string_view text);  // cd/m2, nt, fL; > 0
Candela parse_intensity(std::string_view text);       // cd, kcd; > 0
Lux parse_illuminance(std::string_view text);         // lx, fc; > 0
PerMetre parse_extinction(std::string_view text);     // /m, /km (also 1/m, 1/km); > 0
Metres parse_elevation(std::string_view text);        // m, km, ft; any finite value
double parse_pressure_hpa(std::string_view text);     // hPa, mbar, Pa, kPa, inHg; >= 0
double parse_temperature_c(std::string_view text);    // C (degC), K, F; above 0 K
double parse_speed_m_s(std::string_view text);        // m/s, km/h, kt; > 0
double parse_duration_s(std::string_view text);       // s, ms, min, h; >= 0
double parse_frequency_hz(std::string_view text);     // Hz, kHz; > 0
// An angle in degrees: a plain number, or with "deg" or "°". Finite.
double parse_degrees(std::string_view text);

enum class LengthUnit { metres, feet };
enum class LuminanceUnit { cd_per_m2, foot_lamberts };

// Formatting with the unit symbol, e.g. "2400 ft", "731.52 m", "8 cd/m2". `digits` significant.
std::string format_length(Metres m, LengthUnit unit, int digits = 6);
std::string format_luminance(CandelaPerM2 b, LuminanceUnit unit, int digits = 6);
std::string format_number(double v, int digits = 6);

}  // namespace caligo
