#include "caligo/core/time.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>

namespace caligo {
namespace {

// Days from 1970-01-01 to y-m-d in the proleptic Gregorian calendar. Counting in 400-year eras
// of 146097 days, with the year taken to start on 1 March so that the leap day falls last.
std::int64_t days_from_civil(std::int64_t y, int m, int d) {
  y -= m <= 2 ? 1 : 0;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const std::int64_t year_of_era = y - era * 400;                             // [0, 399]
  const int month_from_march = m > 2 ? m - 3 : m + 9;                         // [0, 11]
  const std::int64_t day_of_year = (153 * month_from_march + 2) / 5 + d - 1;  // [0, 365]
  const std::int64_t day_of_era =
      year_of_era * 365 + year_of_era / 4 - year_of_era / 100 + day_of_year;  // [0, 146096]
  return era * 146097 + day_of_era - 719468;
}

struct Civil {
  std::int64_t y;
  int m, d;
};

Civil civil_from_days(std::int64_t z) {
  z += 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const std::int64_t day_of_era = z - era * 146097;
  const std::int64_t year_of_era =
      (day_of_era - day_of_era / 1460 + day_of_era / 36524 - day_of_era / 146096) / 365;
  const std::int64_t day_of_year =
      day_of_era - (365 * year_of_era + year_of_era / 4 - year_of_era / 100);
  const std::int64_t mp = (5 * day_of_year + 2) / 153;
  const int d = static_cast<int>(day_of_year - (153 * mp + 2) / 5 + 1);
  const int m = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  return {year_of_era + era * 400 + (m <= 2 ? 1 : 0), m, d};
}

bool is_leap(std::int64_t y) {
  return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
}

int days_in_month(std::int64_t y, int m) {
  static constexpr int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return m == 2 && is_leap(y) ? 29 : kDays[m - 1];
}

class Reader {
 public:
  Reader(std::string_view text) : text_(text) {}
  [[nodiscard]] bool done() const { return pos_ >= text_.size(); }
  [[nodiscard]] char peek() const { return done() ? '\0' : text_[pos_]; }
  bool accept(char c) {
    if (peek() != c) return false;
    ++pos_;
    return true;
  }
  // Exactly `n` decimal digits.
  int digits(int n, const char* what) {
    int v = 0;
    for (int i = 0; i < n; ++i) {
      const char c = peek();
      if (c < '0' || c > '9') fail(std::string("expected ") + std::to_string(n) + "-digit " + what);
      v = v * 10 + (c - '0');
      ++pos_;
    }
    return v;
  }
  double fraction() {  // after a '.', one or more digits
    double scale = 0.1, v = 0.0;
    if (peek() < '0' || peek() > '9') fail("expected digits after the decimal point");
    while (peek() >= '0' && peek() <= '9') {
      v += (peek() - '0') * scale;
      scale *= 0.1;
      ++pos_;
    }
    return v;
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw TimeError("time '" + std::string(text_) + "': " + why + " at character " +
                    std::to_string(pos_ + 1) + " (expected ISO 8601 like 2026-12-13T09:55:00Z)");
  }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
};

}  // namespace

UtcTime parse_iso8601(std::string_view text) {
  Reader r(text);
  const int year = r.digits(4, "year");
  if (!r.accept('-')) r.fail("expected '-'");
  const int month = r.digits(2, "month");
  if (!r.accept('-')) r.fail("expected '-'");
  const int day = r.digits(2, "day");
  if (!r.accept('T') && !r.accept('t') && !r.accept(' ')) r.fail("expected 'T' before the time");
  const int hour = r.digits(2, "hour");
  if (!r.accept(':')) r.fail("expected ':'");
  const int minute = r.digits(2, "minute");
  double second = 0.0;
  if (r.accept(':')) {
    second = r.digits(2, "second");
    if (r.accept('.') || r.accept(',')) second += r.fraction();
  }
  int offset_minutes = 0;
  if (r.accept('Z') || r.accept('z')) {
  } else if (r.peek() == '+' || r.peek() == '-') {
    const int sign = r.peek() == '-' ? -1 : 1;
    r.accept(r.peek());
    const int oh = r.digits(2, "offset hour");
    r.accept(':');
    const int om = r.digits(2, "offset minute");
    if (oh > 18 || om > 59) r.fail("UTC offset out of range");
    offset_minutes = sign * (oh * 60 + om);
  } else {
    r.fail("missing zone designator: give 'Z' or a numeric offset such as +02:00");
  }
  if (!r.done()) r.fail("unexpected text");
  if (year < 1000 || year > 3000) r.fail("year outside 1000..3000");
  if (month < 1 || month > 12) r.fail("month outside 01..12");
  if (day < 1 || day > days_in_month(year, month)) r.fail("no such day in that month");
  if (hour > 23) r.fail("hour outside 00..23");
  if (minute > 59) r.fail("minute outside 00..59");
  if (second >= 60.0) r.fail("second outside 00..59");
  const double seconds = static_cast<double>(days_from_civil(year, month, day)) * 86400.0 +
                         hour * 3600.0 + minute * 60.0 + second - offset_minutes * 60.0;
  return UtcTime{seconds};
}

std::string format_iso8601(UtcTime t, bool millis) {
  const double rounded =
      millis ? std::round(t.unix_seconds * 1000.0) / 1000.0 : std::round(t.unix_seconds);
  const double day_start = std::floor(rounded / 86400.0);
  const Civil c = civil_from_days(static_cast<std::int64_t>(day_start));
  const double sod = rounded - day_start * 86400.0;
  const int h = static_cast<int>(sod / 3600.0);
  const int m = static_cast<int>((sod - h * 3600.0) / 60.0);
  const double s = sod - h * 3600.0 - m * 60.0;
  char buf[48];
  if (millis) {
    std::snprintf(buf, sizeof buf, "%04lld-%02d-%02dT%02d:%02d:%06.3fZ",
                  static_cast<long long>(c.y), c.m, c.d, h, m, s);
  } else {
    std::snprintf(buf, sizeof buf, "%04lld-%02d-%02dT%02d:%02d:%02dZ", static_cast<long long>(c.y),
                  c.m, c.d, h, m, static_cast<int>(std::lround(s)));
  }
  return buf;
}

double parse_duration_seconds(std::string_view text) {
  double v = 0.0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || ptr == first) {
    throw TimeError("duration '" + std::string(text) + "' does not start with a number");
  }
  const std::string_view unit(ptr, static_cast<std::size_t>(last - ptr));
  double scale = 0.0;
  if (unit == "s")
    scale = 1.0;
  else if (unit == "min")
    scale = 60.0;
  else if (unit == "h")
    scale = 3600.0;
  else if (unit == "d")
    scale = 86400.0;
  else if (unit.empty()) {
    throw TimeError("duration '" + std::string(text) + "' has no unit: give s, min, h or d");
  } else {
    throw TimeError("duration '" + std::string(text) + "': unknown unit '" + std::string(unit) +
                    "' (s, min, h or d)");
  }
  const double s = v * scale;
  if (!std::isfinite(s) || !(s > 0.0)) {
    throw TimeError("duration '" + std::string(text) + "' must be finite and greater than zero");
  }
  return s;
}

double julian_day_ut(UtcTime t) {
  return t.unix_seconds / 86400.0 + 2440587.5;
}

double decimal_year(UtcTime t) {
  // Mean Gregorian year, from J2000.0 (2000-01-01T12:00 TT ≈ UT for this purpose).
  return 2000.0 + (julian_day_ut(t) - 2451545.0) / 365.2425;
}

// Espenak & Meeus, "Five Millennium Canon of Solar Eclipses" (NASA TP-2006-214141), section 2.6.
double delta_t_seconds(double y) {
  if (y >= 1961 && y < 1986) {
    const double t = y - 1975;
    return 45.45 + 1.067 * t - t * t / 260 - t * t * t / 718;
  }
  if (y >= 1986 && y < 2005) {
    const double t = y - 2000;
    return 63.86 +
           t * (0.3345 + t * (-0.060374 + t * (0.0017275 + t * (0.000651814 + t * 0.00002373599))));
  }
  if (y >= 2005 && y < 2050) {
    const double t = y - 2000;
    return 62.92 + 0.32217 * t + 0.005589 * t * t;
  }
  const double u = (y - 1820) / 100;
  if (y >= 2050 && y < 2150) return -20 + 32 * u * u - 0.5628 * (2150 - y);
  if (y >= 1941 && y < 1961) {
    const double t = y - 1950;
    return 29.07 + 0.407 * t - t * t / 233 + t * t * t / 2547;
  }
  if (y >= 1920 && y < 1941) {
    const double t = y - 1920;
    return 21.20 + 0.84493 * t - 0.076100 * t * t + 0.0020936 * t * t * t;
  }
  return -20 + 32 * u * u;  // long-term parabola (Morrison & Stephenson)
}

double julian_ephemeris_day(UtcTime t, double delta_t_s) {
  return julian_day_ut(t) + delta_t_s / 86400.0;
}

}  // namespace caligo
