// Every unit parser must either return a finite positive SI value or throw UnitError.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "caligo/core/units.hpp"

namespace {

template <class Parser>
void check(Parser parse, std::string_view text) {
  try {
    const double v = parse(text).value();
    if (!std::isfinite(v) || !(v > 0.0)) std::abort();
  } catch (const caligo::UnitError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  check(caligo::parse_length, text);
  check(caligo::parse_luminance, text);
  check(caligo::parse_intensity, text);
  check(caligo::parse_illuminance, text);
  check(caligo::parse_extinction, text);
  // Signed or zero-allowed quantities: finite, or a UnitError.
  for (auto parse : {+[](std::string_view t) { return caligo::parse_elevation(t).value(); },
                     +[](std::string_view t) { return caligo::parse_pressure_hpa(t); },
                     +[](std::string_view t) { return caligo::parse_temperature_c(t); },
                     +[](std::string_view t) { return caligo::parse_degrees(t); }}) {
    try {
      if (!std::isfinite(parse(text))) std::abort();
    } catch (const caligo::UnitError&) {
    }
  }
  return 0;
}
