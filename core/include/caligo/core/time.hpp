// Instants in UTC, their text forms at the edges, and the astronomical time scales behind them.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace caligo {

// An instant, as POSIX seconds since 1970-01-01T00:00:00Z (leap seconds not counted, as in
// POSIX time; the difference from UT1 stays below 0.9 s, i.e. 0.004° of Earth rotation).
struct UtcTime {
  double unix_seconds = 0.0;
  auto operator<=>(const UtcTime&) const = default;
};

class TimeError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// ISO 8601 with a zone designator: "2003-10-17T12:30:30-07:00", "2026-12-13T09:55Z",
// "2026-12-13 09:55:00.25+0530". The date must exist (leap years checked), years 1000..3000.
// A time without "Z" or a numeric offset is refused: local time would be ambiguous.
UtcTime parse_iso8601(std::string_view text);

// "2026-12-13T09:55:00Z" (to the second) or with milliseconds when `millis`.
std::string format_iso8601(UtcTime t, bool millis = false);

// Durations: "<number><unit>" with s, min, h or d; must be finite and > 0. Returns seconds.
double parse_duration_seconds(std::string_view text);

// Julian Day of the instant on the UT scale (UT1 ≈ UTC).
double julian_day_ut(UtcTime t);

// ΔT = TT - UT in seconds, from the polynomial expressions of Espenak & Meeus (NASA, 2006) for
// 1961-2150 and the long-term parabola outside. `decimal_year` e.g. 2026.95.
double delta_t_seconds(double decimal_year);
double decimal_year(UtcTime t);

// Julian Ephemeris Day (TT) = JD(UT) + ΔT / 86400.
double julian_ephemeris_day(UtcTime t, double delta_t_s);

}  // namespace caligo
