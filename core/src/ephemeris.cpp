#include "caligo/core/ephemeris.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace caligo {
namespace {

double wrap360(double deg) {
  const double r = std::fmod(deg, 360.0);
  return r < 0.0 ? r + 360.0 : r;
}

double sin_deg(double d) {
  return std::sin(d * kDeg);
}
double cos_deg(double d) {
  return std::cos(d * kDeg);
}

// Julian centuries of TT from J2000.0.
double centuries(double jde) {
  return (jde - 2451545.0) / 36525.0;
}

// Meeus table 47.A: multiples of D, M, M', F and the coefficients of Σl (1e-6 degree, sine) and
// Σr (1e-3 km, cosine).
struct LongitudeTerm {
  std::int8_t d, m, mp, f;
  std::int32_t sl, sr;
};
constexpr std::array<LongitudeTerm, 60> kMoonLongitudeDistance{{
    {0, 0, 1, 0, 6288774, -20905355},
    {2, 0, -1, 0, 1274027, -3699111},
    {2, 0, 0, 0, 658314, -2955968},
    {0, 0, 2, 0, 213618, -569925},
    {0, 1, 0, 0, -185116, 48888},
    {0, 0, 0, 2, -114332, -3149},
    {2, 0, -2, 0, 58793, 246158},
    {2, -1, -1, 0, 57066, -152138},
    {2, 0, 1, 0, 53322, -170733},
    {2, -1, 0, 0, 45758, -204586},
    {0, 1, -1, 0, -40923, -129620},
    {1, 0, 0, 0, -34720, 108743},
    {0, 1, 1, 0, -30383, 104755},
    {2, 0, 0, -2, 15327, 10321},
    {0, 0, 1, 2, -12528, 0},
    {0, 0, 1, -2, 10980, 79661},
    {4, 0, -1, 0, 10675, -34782},
    {0, 0, 3, 0, 10034, -23210},
    {4, 0, -2, 0, 8548, -21636},
    {2, 1, -1, 0, -7888, 24208},
    {2, 1, 0, 0, -6766, 30824},
    {1, 0, -1, 0, -5163, -8379},
    {1, 1, 0, 0, 4987, -16675},
    {2, -1, 1, 0, 4036, -12831},
    {2, 0, 2, 0, 3994, -10445},
    {4, 0, 0, 0, 3861, -11650},
    {2, 0, -3, 0, 3665, 14403},
    {0, 1, -2, 0, -2689, -7003},
    {2, 0, -1, 2, -2602, 0},
    {2, -1, -2, 0, 2390, 10056},
    {1, 0, 1, 0, -2348, 6322},
    {2, -2, 0, 0, 2236, -9884},
    {0, 1, 2, 0, -2120, 5751},
    {0, 2, 0, 0, -2069, 0},
    {2, -2, -1, 0, 2048, -4950},
    {2, 0, 1, -2, -1773, 4130},
    {2, 0, 0, 2, -1595, 0},
    {4, -1, -1, 0, 1215, -3958},
    {0, 0, 2, 2, -1110, 0},
    {3, 0, -1, 0, -892, 3258},
    {2, 1, 1, 0, -810, 2616},
    {4, -1, -2, 0, 759, -1897},
    {0, 2, -1, 0, -713, -2117},
    {2, 2, -1, 0, -700, 2354},
    {2, 1, -2, 0, 691, 0},
    {2, -1, 0, -2, 596, 0},
    {4, 0, 1, 0, 549, -1423},
    {0, 0, 4, 0, 537, -1117},
    {4, -1, 0, 0, 520, -1571},
    {1, 0, -2, 0, -487, -1739},
    {2, 1, 0, -2, -399, 0},
    {0, 0, 2, -2, -381, -4421},
    {1, 1, 1, 0, 351, 0},
    {3, 0, -2, 0, -340, 0},
    {4, 0, -3, 0, 330, 0},
    {2, -1, 2, 0, 327, 0},
    {0, 2, 1, 0, -323, 1165},
    {1, 1, -1, 0, 299, 0},
    {2, 0, 3, 0, 294, 0},
    {2, 0, -1, -2, 0, 8752},
}};

// Meeus table 47.B: multiples of D, M, M', F and the coefficient of Σb (1e-6 degree, sine).
struct LatitudeTerm {
  std::int8_t d, m, mp, f;
  std::int32_t sb;
};
constexpr std::array<LatitudeTerm, 60> kMoonLatitude{{
    {0, 0, 0, 1, 5128122}, {0, 0, 1, 1, 280602},  {0, 0, 1, -1, 277693}, {2, 0, 0, -1, 173237},
    {2, 0, -1, 1, 55413},  {2, 0, -1, -1, 46271}, {2, 0, 0, 1, 32573},   {0, 0, 2, 1, 17198},
    {2, 0, 1, -1, 9266},   {0, 0, 2, -1, 8822},   {2, -1, 0, -1, 8216},  {2, 0, -2, -1, 4324},
    {2, 0, 1, 1, 4200},    {2, 1, 0, -1, -3359},  {2, -1, -1, 1, 2463},  {2, -1, 0, 1, 2211},
    {2, -1, -1, -1, 2065}, {0, 1, -1, -1, -1870}, {4, 0, -1, -1, 1828},  {0, 1, 0, 1, -1794},
    {0, 0, 0, 3, -1749},   {0, 1, -1, 1, -1565},  {1, 0, 0, 1, -1491},   {0, 1, 1, 1, -1475},
    {0, 1, 1, -1, -1410},  {0, 1, 0, -1, -1344},  {1, 0, 0, -1, -1335},  {0, 0, 3, 1, 1107},
    {4, 0, 0, -1, 1021},   {4, 0, -1, 1, 833},    {0, 0, 1, -3, 777},    {4, 0, -2, 1, 671},
    {2, 0, 0, -3, 607},    {2, 0, 2, -1, 596},    {2, -1, 1, -1, 491},   {2, 0, -2, 1, -451},
    {0, 0, 3, -1, 439},    {2, 0, 2, 1, 422},     {2, 0, -3, -1, 421},   {2, 1, -1, 1, -366},
    {2, 1, 0, 1, -351},    {4, 0, 0, 1, 331},     {2, -1, 1, 1, 315},    {2, -2, 0, -1, 302},
    {0, 0, 1, 3, -283},    {2, 1, 1, -1, -229},   {1, 1, 0, -1, 223},    {1, 1, 0, 1, 223},
    {0, 1, -2, -1, -220},  {2, 1, -1, -1, -220},  {1, 0, 1, 1, -185},    {2, -1, -2, -1, 181},
    {0, 1, 2, 1, -177},    {4, 0, -2, -1, 176},   {4, -1, -1, -1, 166},  {1, 0, 1, -1, -164},
    {4, 0, 1, -1, 132},    {1, 0, -1, -1, -119},  {4, -1, 0, -1, 115},   {2, -2, 0, 1, 107},
}};

// Ecliptic (λ, β) of date to equatorial (α, δ) with obliquity ε, Meeus 13.3-13.4 (radians).
void ecliptic_to_equatorial(double lambda, double beta, double eps, double& ra, double& dec) {
  ra = std::atan2(std::sin(lambda) * std::cos(eps) - std::tan(beta) * std::sin(eps),
                  std::cos(lambda));
  dec =
      std::asin(std::sin(beta) * std::cos(eps) + std::cos(beta) * std::sin(eps) * std::sin(lambda));
}

}  // namespace

double refraction_deg(double e0, const RefractionConditions& air) {
  if (!(air.pressure_hpa > 0.0)) return 0.0;
  const auto saemundsson = [&](double e) {
    return (air.pressure_hpa / 1010.0) * (283.0 / (273.0 + air.temperature_c)) * 1.02 /
           (60.0 * std::tan((e + 10.3 / (e + 5.11)) * kDeg));
  };
  if (e0 >= -1.0) return saemundsson(e0);
  if (e0 <= -3.0) return 0.0;
  return saemundsson(-1.0) * (e0 + 3.0) / 2.0;
}

// Meeus chapter 22, the form good to 0.5" in Δψ and 0.1" in Δε; mean obliquity eq. 22.2.
Nutation nutation(double jde) {
  const double t = centuries(jde);
  const double omega = 125.04452 - 1934.136261 * t;
  const double l_sun = 280.4665 + 36000.7698 * t;
  const double l_moon = 218.3165 + 481267.8813 * t;
  const double dpsi_arcsec = -17.20 * sin_deg(omega) - 1.32 * sin_deg(2 * l_sun) -
                             0.23 * sin_deg(2 * l_moon) + 0.21 * sin_deg(2 * omega);
  const double deps_arcsec = 9.20 * cos_deg(omega) + 0.57 * cos_deg(2 * l_sun) +
                             0.10 * cos_deg(2 * l_moon) - 0.09 * cos_deg(2 * omega);
  const double eps0_arcsec =
      84381.448 - 46.8150 * t - 0.00059 * t * t + 0.001813 * t * t * t;  // 23°26'21.448"
  Nutation n;
  n.longitude_rad = dpsi_arcsec / 3600.0 * kDeg;
  n.obliquity_rad = deps_arcsec / 3600.0 * kDeg;
  n.mean_obliquity_rad = eps0_arcsec / 3600.0 * kDeg;
  n.true_obliquity_rad = n.mean_obliquity_rad + n.obliquity_rad;
  return n;
}

// Meeus chapter 25, eqs. 25.2-25.8 and the apparent-place corrections that follow them.
SunGeocentric sun_geocentric(double jde) {
  const double t = centuries(jde);
  const double l0 = 280.46646 + 36000.76983 * t + 0.0003032 * t * t;  // mean longitude
  const double m = 357.52911 + 35999.05029 * t - 0.0001537 * t * t;   // mean anomaly
  const double e = 0.016708634 - 0.000042037 * t - 0.0000001267 * t * t;
  const double c = (1.914602 - 0.004817 * t - 0.000014 * t * t) * sin_deg(m) +
                   (0.019993 - 0.000101 * t) * sin_deg(2 * m) + 0.000289 * sin_deg(3 * m);
  const double true_longitude = l0 + c;
  const double v = m + c;  // true anomaly
  const double r_au = 1.000001018 * (1 - e * e) / (1 + e * cos_deg(v));
  const double omega = 125.04 - 1934.136 * t;
  // Nutation in longitude and aberration together, Meeus's -0.00569° - 0.00478° sin Ω.
  const double lambda = true_longitude - 0.00569 - 0.00478 * sin_deg(omega);
  const double eps0 = (84381.448 - 46.8150 * t - 0.00059 * t * t + 0.001813 * t * t * t) / 3600.0;
  const double eps = eps0 + 0.00256 * cos_deg(omega);
  double ra = 0.0, dec = 0.0;
  ecliptic_to_equatorial(lambda * kDeg, 0.0, eps * kDeg, ra, dec);
  return {wrap360(lambda), wrap360(ra / kDeg), dec / kDeg, r_au};
}

// Meeus chapter 47: fundamental arguments 47.1-47.5, E (47.6), tables 47.A/B and the additive
// terms for Venus (A1), Jupiter (A2) and the Earth's flattening (L' - F, A3).
MoonGeocentric moon_geocentric(double jde) {
  const double t = centuries(jde);
  const double lp =
      218.3164477 + t * (481267.88123421 + t * (-0.0015786 + t * (1.0 / 538841 - t / 65194000)));
  const double d =
      297.8501921 + t * (445267.1114034 + t * (-0.0018819 + t * (1.0 / 545868 - t / 113065000)));
  const double m = 357.5291092 + t * (35999.0502909 + t * (-0.0001536 + t / 24490000));
  const double mp =
      134.9633964 + t * (477198.8675055 + t * (0.0087414 + t * (1.0 / 69699 - t / 14712000)));
  const double f =
      93.2720950 + t * (483202.0175233 + t * (-0.0036539 + t * (-1.0 / 3526000 + t / 863310000)));
  const double a1 = 119.75 + 131.849 * t;
  const double a2 = 53.09 + 479264.290 * t;
  const double a3 = 313.45 + 481266.484 * t;
  const double e = 1 - 0.002516 * t - 0.0000074 * t * t;
  const double e_power[3] = {1.0, e, e * e};

  double sl = 0.0, sr = 0.0, sb = 0.0;
  for (const LongitudeTerm& k : kMoonLongitudeDistance) {
    const double arg = (k.d * d + k.m * m + k.mp * mp + k.f * f) * kDeg;
    const double scale = e_power[std::abs(k.m)];
    sl += k.sl * scale * std::sin(arg);
    sr += k.sr * scale * std::cos(arg);
  }
  for (const LatitudeTerm& k : kMoonLatitude) {
    const double arg = (k.d * d + k.m * m + k.mp * mp + k.f * f) * kDeg;
    sb += k.sb * e_power[std::abs(k.m)] * std::sin(arg);
  }
  sl += 3958 * sin_deg(a1) + 1962 * sin_deg(lp - f) + 318 * sin_deg(a2);
  sb += -2235 * sin_deg(lp) + 382 * sin_deg(a3) + 175 * sin_deg(a1 - f) + 175 * sin_deg(a1 + f) +
        127 * sin_deg(lp - mp) - 115 * sin_deg(lp + mp);

  MoonGeocentric moon;
  moon.longitude_deg = wrap360(lp + sl / 1e6);
  moon.latitude_deg = sb / 1e6;
  moon.distance_km = 385000.56 + sr / 1000.0;
  moon.horizontal_parallax_deg = std::asin(6378.14 / moon.distance_km) / kDeg;
  const Nutation n = nutation(jde);
  moon.apparent_longitude_deg = wrap360(moon.longitude_deg + n.longitude_rad / kDeg);
  double ra = 0.0, dec = 0.0;
  ecliptic_to_equatorial(moon.apparent_longitude_deg * kDeg, moon.latitude_deg * kDeg,
                         n.true_obliquity_rad, ra, dec);
  moon.right_ascension_deg = wrap360(ra / kDeg);
  moon.declination_deg = dec / kDeg;
  return moon;
}

MoonPhase moon_phase(const SunGeocentric& sun, const MoonGeocentric& moon) {
  constexpr double kAuKm = 149597870.7;
  const double d0 = sun.declination_deg * kDeg, a0 = sun.right_ascension_deg * kDeg;
  const double d1 = moon.declination_deg * kDeg, a1 = moon.right_ascension_deg * kDeg;
  // Geocentric elongation ψ (48.2), then the phase angle i (48.3).
  const double cos_psi =
      std::sin(d0) * std::sin(d1) + std::cos(d0) * std::cos(d1) * std::cos(a0 - a1);
  const double psi = std::acos(std::fmax(-1.0, std::fmin(1.0, cos_psi)));
  const double r = sun.distance_au * kAuKm;
  const double i = std::atan2(r * std::sin(psi), moon.distance_km - r * std::cos(psi));
  return {i / kDeg, (1 + std::cos(i)) / 2};
}

HorizontalPosition horizontal_position(double ra_deg, double dec_deg, double parallax_deg,
                                       double jd_ut, double jde, const Observer& obs,
                                       const RefractionConditions& air) {
  // Apparent sidereal time at Greenwich (Meeus 12.4 plus the equation of the equinoxes).
  const double t_ut = centuries(jd_ut);
  const Nutation n = nutation(jde);
  const double gmst = 280.46061837 + 360.98564736629 * (jd_ut - 2451545.0) +
                      0.000387933 * t_ut * t_ut - t_ut * t_ut * t_ut / 38710000.0;
  const double gast = gmst + n.longitude_rad / kDeg * std::cos(n.true_obliquity_rad);
  const double hour_angle = (gast + obs.longitude_deg - ra_deg) * kDeg;

  // Observer's geocentric position (Meeus chapter 11): b/a of the IAU 1976 ellipsoid.
  const double phi = obs.latitude_deg * kDeg;
  constexpr double kBOverA = 0.99664719;
  const double u = std::atan(kBOverA * std::tan(phi));
  const double h_ratio = obs.elevation.value() / 6378140.0;
  const double rho_sin = kBOverA * std::sin(u) + h_ratio * std::sin(phi);
  const double rho_cos = std::cos(u) + h_ratio * std::cos(phi);

  // Topocentric place (Meeus 40.2-40.3).
  const double dec = dec_deg * kDeg;
  const double sin_pi = std::sin(parallax_deg * kDeg);
  const double denom = std::cos(dec) - rho_cos * sin_pi * std::cos(hour_angle);
  const double d_ra = std::atan2(-rho_cos * sin_pi * std::sin(hour_angle), denom);
  const double dec_topo = std::atan2((std::sin(dec) - rho_sin * sin_pi) * std::cos(d_ra), denom);
  const double h_topo = hour_angle - d_ra;

  // Horizontal coordinates (Meeus 13.5-13.6), azimuth turned from south-based to north-based.
  const double az_south = std::atan2(
      std::sin(h_topo) * std::cos(dec_topo),
      std::cos(h_topo) * std::cos(dec_topo) * std::sin(phi) - std::sin(dec_topo) * std::cos(phi));
  const double sin_alt =
      std::sin(phi) * std::sin(dec_topo) + std::cos(phi) * std::cos(dec_topo) * std::cos(h_topo);
  const double e0 = std::asin(std::fmax(-1.0, std::fmin(1.0, sin_alt))) / kDeg;
  HorizontalPosition p;
  p.azimuth_deg = wrap360(az_south / kDeg + 180.0);
  p.geometric_elevation_deg = e0;
  p.elevation_deg = e0 + refraction_deg(e0, air);
  return p;
}

Ephemeris ephemeris(UtcTime t, const Observer& obs, const RefractionConditions& air,
                    double delta_t_s) {
  if (!(std::fabs(obs.latitude_deg) <= 90.0)) {
    throw std::invalid_argument("latitude must lie in -90..90 degrees");
  }
  if (!(std::fabs(obs.longitude_deg) <= 180.0)) {
    throw std::invalid_argument("longitude must lie in -180..180 degrees");
  }
  if (!std::isfinite(obs.elevation.value()) || std::fabs(obs.elevation.value()) > 1e5) {
    throw std::invalid_argument("elevation must be finite and within ±100 km");
  }
  if (!std::isfinite(t.unix_seconds)) throw std::invalid_argument("time must be finite");
  const double dt = std::isfinite(delta_t_s) ? delta_t_s : delta_t_seconds(decimal_year(t));
  const double jd = julian_day_ut(t);
  const double jde = julian_ephemeris_day(t, dt);
  Ephemeris e;
  e.sun = sun_geocentric(jde);
  e.moon = moon_geocentric(jde);
  e.phase = moon_phase(e.sun, e.moon);
  // The sun's equatorial horizontal parallax: 8.794" at 1 au.
  const double sun_parallax_deg = 8.794 / 3600.0 / e.sun.distance_au;
  e.sun_horizontal = horizontal_position(e.sun.right_ascension_deg, e.sun.declination_deg,
                                         sun_parallax_deg, jd, jde, obs, air);
  e.moon_horizontal = horizontal_position(e.moon.right_ascension_deg, e.moon.declination_deg,
                                          e.moon.horizontal_parallax_deg, jd, jde, obs, air);
  return e;
}

}  // namespace caligo
