#include "caligo/core/units.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <span>

namespace caligo {
namespace {

struct UnitSpelling {
  std::string_view symbol;  // compared case-insensitively
  double to_si;             // SI value = number * to_si + offset
  double offset = 0.0;      // only temperatures have one
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

bool same_symbol(std::string_view given, std::string_view symbol) {
  if (given.size() != symbol.size()) return false;
  for (std::size_t i = 0; i < given.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(given[i])) !=
        std::tolower(static_cast<unsigned char>(symbol[i])))
      return false;
  }
  return true;
}

// Parses "<number><unit>" and returns the value in SI. `kind` and `expected` go into messages.
enum class Sign { positive, non_negative, any };

double parse_quantity(std::string_view text, std::string_view kind, std::string_view expected,
                      std::span<const UnitSpelling> units, Sign sign = Sign::positive) {
  const std::string_view s = trim(text);
  if (s.empty()) {
    throw UnitError("empty value: expected " + std::string(kind) + " in " + std::string(expected));
  }
  double number = 0.0;
  const char* first = s.data();
  const char* last = s.data() + s.size();
  // from_chars accepts "nan"/"inf" spellings; they are refused below as non-finite.
  const auto [ptr, ec] = std::from_chars(first, last, number);
  if (ec == std::errc::result_out_of_range) {
    throw UnitError("'" + std::string(s) + "' is out of the range of a double");
  }
  if (ec != std::errc() || ptr == first) {
    throw UnitError("'" + std::string(s) + "' does not start with a number: expected " +
                    std::string(kind) + " such as 10" + std::string(units.front().symbol) +
                    " (units: " + std::string(expected) + ")");
  }
  if (!std::isfinite(number)) {
    throw UnitError("'" + std::string(s) + "' is not a finite number");
  }
  const std::string_view unit = trim(std::string_view(ptr, static_cast<std::size_t>(last - ptr)));
  if (unit.empty()) {
    throw UnitError("'" + std::string(s) + "' has no unit: give " + std::string(kind) + " in " +
                    std::string(expected));
  }
  const auto it = std::find_if(units.begin(), units.end(),
                               [&](const UnitSpelling& u) { return same_symbol(unit, u.symbol); });
  if (it == units.end()) {
    throw UnitError("unknown unit '" + std::string(unit) + "' for " + std::string(kind) +
                    ": expected " + std::string(expected));
  }
  const double si = number * it->to_si + it->offset;
  if (!std::isfinite(si)) {
    throw UnitError("'" + std::string(s) + "' overflows when converted to SI");
  }
  if (sign == Sign::positive && !(si > 0.0)) {
    throw UnitError("'" + std::string(s) + "': " + std::string(kind) +
                    " must be greater than zero");
  }
  if (sign == Sign::non_negative && si < 0.0) {
    throw UnitError("'" + std::string(s) + "': " + std::string(kind) + " must not be negative");
  }
  return si;
}

constexpr std::array kLengthUnits{
    UnitSpelling{"m", 1.0},
    UnitSpelling{"km", 1000.0},
    UnitSpelling{"ft", kMetresPerFoot},
    UnitSpelling{"sm", kMetresPerStatuteMile},   // as visibilities are given
    UnitSpelling{"nm", kMetresPerNauticalMile},  // aviation's NM, not nanometres
};
constexpr std::array kLuminanceUnits{
    UnitSpelling{"cd/m2", 1.0},
    UnitSpelling{"cd/m^2", 1.0},
    UnitSpelling{"cd/m\xc2\xb2", 1.0},  // cd/m²
    UnitSpelling{"nt", 1.0},
    UnitSpelling{"fL", kCdM2PerFootLambert},
    UnitSpelling{"ftL", kCdM2PerFootLambert},
};
constexpr std::array kIntensityUnits{
    UnitSpelling{"cd", 1.0},
    UnitSpelling{"kcd", 1000.0},
};
constexpr std::array kIlluminanceUnits{
    UnitSpelling{"lx", 1.0},
    UnitSpelling{"lux", 1.0},
    UnitSpelling{"fc", kLuxPerFootCandle},
};
// 1 kt = 1852 m / 3600 s (the international nautical mile).
constexpr std::array kSpeedUnits{
    UnitSpelling{"m/s", 1.0},
    UnitSpelling{"km/h", 1000.0 / 3600.0},
    UnitSpelling{"kt", kMetresPerNauticalMile / 3600.0},
};
constexpr std::array kDurationUnits{
    UnitSpelling{"s", 1.0},
    UnitSpelling{"ms", 1e-3},
    UnitSpelling{"min", 60.0},
    UnitSpelling{"h", 3600.0},
};
constexpr std::array kFrequencyUnits{
    UnitSpelling{"Hz", 1.0},
    UnitSpelling{"kHz", 1000.0},
};
constexpr std::array kExtinctionUnits{
    UnitSpelling{"/m", 1.0},
    UnitSpelling{"1/m", 1.0},
    UnitSpelling{"/km", 1e-3},
    UnitSpelling{"1/km", 1e-3},
};

constexpr std::array kPressureUnits{
    UnitSpelling{"hPa", 1.0},  UnitSpelling{"mbar", 1.0},           UnitSpelling{"Pa", 0.01},
    UnitSpelling{"kPa", 10.0}, UnitSpelling{"inHg", 33.8638866667},
};
// Temperatures are returned in °C, the unit the refraction formula takes.
constexpr std::array kTemperatureUnits{
    UnitSpelling{"C", 1.0},
    UnitSpelling{"\xc2\xb0"
                 "C",
                 1.0},  // °C
    UnitSpelling{"degC", 1.0},
    UnitSpelling{"K", 1.0, -273.15},
    UnitSpelling{"F", 5.0 / 9.0, -32.0 * 5.0 / 9.0},
};
constexpr std::array kAngleUnits{
    UnitSpelling{"deg", 1.0}, UnitSpelling{"\xc2\xb0", 1.0},  // °
};

}  // namespace

Metres parse_length(std::string_view text) {
  return Metres(parse_quantity(text, "a length", "m, km, ft, sm or nm", kLengthUnits));
}

CandelaPerM2 parse_luminance(std::string_view text) {
  return CandelaPerM2(parse_quantity(text, "a luminance", "cd/m2, nt or fL", kLuminanceUnits));
}

Candela parse_intensity(std::string_view text) {
  return Candela(parse_quantity(text, "a luminous intensity", "cd or kcd", kIntensityUnits));
}

Lux parse_illuminance(std::string_view text) {
  return Lux(parse_quantity(text, "an illuminance", "lx or fc", kIlluminanceUnits));
}

PerMetre parse_extinction(std::string_view text) {
  return PerMetre(parse_quantity(text, "an extinction coefficient", "/m or /km", kExtinctionUnits));
}

double parse_speed_m_s(std::string_view text) {
  return parse_quantity(text, "a speed", "m/s, km/h or kt", kSpeedUnits);
}

double parse_duration_s(std::string_view text) {
  return parse_quantity(text, "a duration", "s, ms, min or h", kDurationUnits, Sign::non_negative);
}

double parse_frequency_hz(std::string_view text) {
  return parse_quantity(text, "a frequency", "Hz or kHz", kFrequencyUnits);
}

Metres parse_elevation(std::string_view text) {
  return Metres(
      parse_quantity(text, "an elevation", "m, km, ft, sm or nm", kLengthUnits, Sign::any));
}

double parse_pressure_hpa(std::string_view text) {
  return parse_quantity(text, "a pressure", "hPa, mbar, Pa, kPa or inHg", kPressureUnits,
                        Sign::non_negative);
}

double parse_temperature_c(std::string_view text) {
  const double c =
      parse_quantity(text, "a temperature", "C (degC), K or F", kTemperatureUnits, Sign::any);
  if (!(c > -273.15)) {
    throw UnitError("'" + std::string(trim(text)) + "' is at or below absolute zero");
  }
  return c;
}

double parse_degrees(std::string_view text) {
  const std::string_view s = trim(text);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec == std::errc() && ptr == s.data() + s.size() && !s.empty()) {
    if (!std::isfinite(v)) throw UnitError("'" + std::string(s) + "' is not a finite number");
    return v;
  }
  return parse_quantity(text, "an angle", "degrees (deg)", kAngleUnits, Sign::any);
}

std::string format_number(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", std::clamp(digits, 1, 17), v);
  return buf;
}

std::string format_length(Metres m, LengthUnit unit, int digits) {
  return unit == LengthUnit::feet ? format_number(to_feet(m), digits) + " ft"
                                  : format_number(m.value(), digits) + " m";
}

std::string format_luminance(CandelaPerM2 b, LuminanceUnit unit, int digits) {
  return unit == LuminanceUnit::foot_lamberts ? format_number(to_foot_lamberts(b), digits) + " fL"
                                              : format_number(b.value(), digits) + " cd/m2";
}

}  // namespace caligo
