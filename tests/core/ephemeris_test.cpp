#include "caligo/core/ephemeris.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace caligo {
namespace {

double angle_diff(double a, double b) {
  const double d = std::fmod(a - b + 540.0, 360.0) - 180.0;
  return std::fabs(d);
}

TEST(Sun, MeeusExample25a) {
  // 1992 October 13, 0h TD: apparent α = 198.38083°, δ = -7.78507°.
  const SunGeocentric s = sun_geocentric(2448908.5);
  EXPECT_NEAR(s.right_ascension_deg, 198.38083, 1e-5);
  EXPECT_NEAR(s.declination_deg, -7.78507, 1e-5);
  EXPECT_NEAR(s.distance_au, 0.99766, 1e-5);
}

TEST(Sun, NrelSpaReferencePointWithin0_01Degree) {
  // Reda & Andreas, NREL SPA: 2003-10-17 12:30:30 at zone -7, ΔT 67 s, 39.742476 N 105.1786 W,
  // 1830.14 m, 820 mbar, 11 °C -> topocentric zenith 50.111622°, azimuth 194.340241°.
  const Observer denver{39.742476, -105.1786, Metres(1830.14)};
  const Ephemeris e = ephemeris(parse_iso8601("2003-10-17T12:30:30-07:00"), denver,
                                RefractionConditions{820.0, 11.0}, 67.0);
  EXPECT_NEAR(90.0 - e.sun_horizontal.elevation_deg, 50.111622, 0.01);
  EXPECT_LT(angle_diff(e.sun_horizontal.azimuth_deg, 194.340241), 0.01);
}

TEST(Moon, MeeusExample47a) {
  // 1992 April 12, 0h TD.
  const MoonGeocentric m = moon_geocentric(2448724.5);
  EXPECT_NEAR(m.longitude_deg, 133.162655, 1e-6);
  EXPECT_NEAR(m.latitude_deg, -3.229126, 1e-6);
  EXPECT_NEAR(m.distance_km, 368409.7, 0.1);
  EXPECT_NEAR(m.horizontal_parallax_deg, 0.991990, 1e-6);
  // The apparent place uses the 0.5" nutation: within 0.2" of Meeus's full-series values.
  EXPECT_NEAR(m.right_ascension_deg, 134.688470, 6e-5);
  EXPECT_NEAR(m.declination_deg, 13.768368, 6e-5);
}

TEST(Moon, MeeusExample48a) {
  const MoonPhase p = moon_phase(sun_geocentric(2448724.5), moon_geocentric(2448724.5));
  EXPECT_NEAR(p.phase_angle_deg, 69.0756, 1e-3);
  EXPECT_NEAR(p.illuminated_fraction, 0.6786, 1e-4);
}

TEST(Moon, TopocentricParallaxLowersTheMoonByUpToItsHorizontalParallax) {
  // Parallax pushes the topocentric moon down by π cos(h): near the horizon about 1°.
  const MoonGeocentric m = moon_geocentric(2448724.5);
  const double jd = 2448724.5 - 59.0 / 86400.0;
  const Observer equator{0.0, 0.0, Metres(0.0)};
  const RefractionConditions airless{0.0, 15.0};
  const HorizontalPosition topo =
      horizontal_position(m.right_ascension_deg, m.declination_deg, m.horizontal_parallax_deg, jd,
                          2448724.5, equator, airless);
  const HorizontalPosition geo = horizontal_position(m.right_ascension_deg, m.declination_deg, 0.0,
                                                     jd, 2448724.5, equator, airless);
  const double drop = geo.geometric_elevation_deg - topo.geometric_elevation_deg;
  EXPECT_NEAR(drop, m.horizontal_parallax_deg * std::cos(geo.geometric_elevation_deg * kPi / 180),
              0.01);
}

TEST(Refraction, ZeroPressureIsAirless) {
  EXPECT_EQ(refraction_deg(0.0, RefractionConditions{0.0, 10.0}), 0.0);
  EXPECT_EQ(refraction_deg(30.0, RefractionConditions{0.0, 10.0}), 0.0);
}

TEST(Refraction, SaemundssonValuesAndAContinuousRisingExtension) {
  const RefractionConditions standard{1010.0, 10.0};
  // Sæmundsson, for a true altitude: 1.02'/tan(10.3/5.11 deg) = 29.0' at 0°, 1.01' at 45°;
  // a true altitude of -0.57° is seen at about 0° (34' of refraction, the horizon value).
  EXPECT_NEAR(refraction_deg(0.0, standard) * 60.0, 28.98, 0.01);
  EXPECT_NEAR(refraction_deg(45.0, standard) * 60.0, 1.013, 0.001);
  EXPECT_NEAR(-0.57 + refraction_deg(-0.57, standard), 0.0, 0.02);
  double last_apparent = -10.0 + refraction_deg(-10.0, standard);
  for (double e0 = -10.0 + 0.001; e0 <= 10.0; e0 += 0.001) {
    const double apparent = e0 + refraction_deg(e0, standard);
    EXPECT_GT(apparent, last_apparent) << e0;
    EXPECT_LT(apparent - last_apparent, 0.002) << e0;  // no step
    last_apparent = apparent;
  }
}

TEST(Ephemeris, RefusesBadObservers) {
  const UtcTime t = parse_iso8601("2026-06-21T12:00Z");
  EXPECT_THROW((void)ephemeris(t, Observer{91.0, 0.0, Metres(0.0)}, {}), std::invalid_argument);
  EXPECT_THROW((void)ephemeris(t, Observer{NAN, 0.0, Metres(0.0)}, {}), std::invalid_argument);
  EXPECT_THROW((void)ephemeris(t, Observer{0.0, 181.0, Metres(0.0)}, {}), std::invalid_argument);
}

TEST(Ephemeris, SunIsHighAtLocalNoonOnTheSolsticeAtTheTropic) {
  // 2026-06-21 near 12:00 local solar time at 23.44 N, 0 E: the sun stands near the zenith.
  const Ephemeris e = ephemeris(parse_iso8601("2026-06-21T12:02:00Z"),
                                Observer{23.44, 0.0, Metres(0.0)}, RefractionConditions{0.0, 15});
  EXPECT_GT(e.sun_horizontal.elevation_deg, 89.0);
}

}  // namespace
}  // namespace caligo
