// ISO 8601 instants, durations and sky conditions: a valid value or the parser's own error.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string_view>

#include "caligo/core/illumination.hpp"
#include "caligo/core/time.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const caligo::UtcTime t = caligo::parse_iso8601(text);
    if (!std::isfinite(t.unix_seconds)) std::abort();
    // Whatever parses formats back to text that parses to the same second.
    const caligo::UtcTime again = caligo::parse_iso8601(caligo::format_iso8601(t, true));
    if (std::fabs(again.unix_seconds - t.unix_seconds) > 1e-3) std::abort();
  } catch (const caligo::TimeError&) {
  }
  try {
    const double s = caligo::parse_duration_seconds(text);
    if (!std::isfinite(s) || !(s > 0.0)) std::abort();
  } catch (const caligo::TimeError&) {
  }
  try {
    const caligo::SkyCondition c = caligo::parse_sky_condition(text);
    if (!(c.divisor >= 1.0) || !std::isfinite(c.divisor)) std::abort();
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
