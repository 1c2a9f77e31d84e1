#include "caligo/core/time.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace caligo {
namespace {

TEST(Time, ParsesZoneDesignators) {
  EXPECT_EQ(parse_iso8601("1970-01-01T00:00:00Z").unix_seconds, 0.0);
  EXPECT_EQ(parse_iso8601("1970-01-01T01:00:00+01:00").unix_seconds, 0.0);
  EXPECT_EQ(parse_iso8601("1969-12-31T17:00-0700").unix_seconds, 0.0);
  EXPECT_EQ(parse_iso8601("2000-01-01 12:00:00z").unix_seconds, 946728000.0);
  EXPECT_NEAR(parse_iso8601("2026-12-13T09:55:00.25Z").unix_seconds, 1797155700.25, 1e-6);
}

TEST(Time, JulianDaysAreTheAstronomicalOnes) {
  // J2000.0 is JD 2451545.0 at 2000-01-01T12:00 (UT here); Meeus example 7.a: 1957-10-04.81
  // is JD 2436116.31.
  EXPECT_DOUBLE_EQ(julian_day_ut(parse_iso8601("2000-01-01T12:00:00Z")), 2451545.0);
  EXPECT_NEAR(julian_day_ut(parse_iso8601("1957-10-04T19:26:24Z")), 2436116.31, 1e-8);
  EXPECT_NEAR(julian_ephemeris_day(parse_iso8601("2000-01-01T12:00:00Z"), 64.0),
              2451545.0 + 64.0 / 86400.0, 1e-9);
}

TEST(Time, LeapYearsAndBadDates) {
  EXPECT_NO_THROW(parse_iso8601("2024-02-29T00:00Z"));
  EXPECT_NO_THROW(parse_iso8601("2000-02-29T00:00Z"));
  EXPECT_THROW(parse_iso8601("2100-02-29T00:00Z"), TimeError);
  EXPECT_THROW(parse_iso8601("2023-02-29T00:00Z"), TimeError);
  EXPECT_THROW(parse_iso8601("2023-04-31T00:00Z"), TimeError);
  EXPECT_THROW(parse_iso8601("2023-13-01T00:00Z"), TimeError);
  EXPECT_THROW(parse_iso8601("2023-01-01T24:00Z"), TimeError);
  EXPECT_THROW(parse_iso8601("2023-01-01T23:60Z"), TimeError);
  EXPECT_THROW(parse_iso8601("2023-01-01T23:59:60Z"), TimeError);
  EXPECT_THROW(parse_iso8601("0999-01-01T00:00Z"), TimeError);
  EXPECT_THROW(parse_iso8601("2023-01-01T00:00+19:00"), TimeError);
}

TEST(Time, RefusesAmbiguousOrMalformedText) {
  try {
    (void)parse_iso8601("2023-01-01T12:00:00");
    FAIL();
  } catch (const TimeError& e) {
    EXPECT_NE(std::string(e.what()).find("zone designator"), std::string::npos);
  }
  for (const char* bad : {"", "yesterday", "2023-1-01T00:00Z", "2023-01-01", "2023-01-01T00:00Zx",
                          "2023-01-01T00:00:00.Z", "2023/01/01T00:00Z"}) {
    EXPECT_THROW((void)parse_iso8601(bad), TimeError) << bad;
  }
}

TEST(Time, FormatsRoundTrip) {
  for (const char* s : {"2003-10-17T19:30:30Z", "1992-04-12T00:00:00Z", "2026-12-31T23:59:59Z",
                        "1000-03-01T00:00:00Z"}) {
    EXPECT_EQ(format_iso8601(parse_iso8601(s)), s);
  }
  EXPECT_EQ(format_iso8601(parse_iso8601("2026-12-13T09:55:00.25Z"), true),
            "2026-12-13T09:55:00.250Z");
}

TEST(Time, Durations) {
  EXPECT_EQ(parse_duration_seconds("10min"), 600.0);
  EXPECT_EQ(parse_duration_seconds("30s"), 30.0);
  EXPECT_EQ(parse_duration_seconds("1.5h"), 5400.0);
  EXPECT_EQ(parse_duration_seconds("2d"), 172800.0);
  for (const char* bad : {"10", "0min", "-5s", "5 furlongs", "nanmin", "infs", ""}) {
    EXPECT_THROW((void)parse_duration_seconds(bad), TimeError) << bad;
  }
}

TEST(Time, DeltaTFollowsThePublishedPolynomials) {
  // Observed ΔT: 64.69 s at 2005.0, 64.5 s in late 2003 (the NREL SPA case uses 67 s, a
  // prediction), 33.2 s in 1960.
  EXPECT_NEAR(delta_t_seconds(2005.0), 62.92 + 0.32217 * 5 + 0.005589 * 25, 1e-9);
  EXPECT_NEAR(delta_t_seconds(2005.0), 64.69, 0.1);
  EXPECT_NEAR(delta_t_seconds(2003.8), 64.6, 0.5);
  EXPECT_NEAR(delta_t_seconds(1960.0), 33.1, 1.0);
  // Continuous across the 2005 and 2050 seams to a fraction of a second.
  EXPECT_NEAR(delta_t_seconds(2005.0 - 1e-9), delta_t_seconds(2005.0), 1.0);
  EXPECT_NEAR(delta_t_seconds(2050.0 - 1e-9), delta_t_seconds(2050.0), 1.0);
}

}  // namespace
}  // namespace caligo
