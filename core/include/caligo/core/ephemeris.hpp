// Where the sun and the moon are in the observer's sky.
//
// Sun: Meeus, Astronomical Algorithms (2nd ed.), chapter 25, the method of stated accuracy 0.01°
// (mean elements and the equation of the centre), with Meeus's own nutation/aberration terms.
// Moon: Meeus chapter 47 (ELP-2000/82 truncated: 60 terms in longitude and distance, 60 in
// latitude), nutation from chapter 22 (the 0.5" form). Both made topocentric with the
// observer's parallax (chapter 40) and turned into horizontal coordinates (chapter 13) with the
// apparent sidereal time (chapter 12). Refraction: Sæmundsson's formula for a true altitude,
// scaled by pressure and temperature (as in the NREL SPA, Reda & Andreas 2008, eq. 42).
#pragma once

#include <limits>

#include "caligo/core/time.hpp"
#include "caligo/core/units.hpp"

namespace caligo {

struct Observer {
  double latitude_deg = 0.0;   // geodetic, north positive, -90..90
  double longitude_deg = 0.0;  // east positive, -180..180
  Metres elevation{0.0};       // above the ellipsoid (mean sea level is close enough)
};

// Air along the line of sight, for refraction. pressure_hpa = 0 means no refraction (the airless,
// geometric case), so positions can be compared with tools that print geometric altitudes.
struct RefractionConditions {
  double pressure_hpa = 1013.25;
  double temperature_c = 15.0;
};

// Refraction (degrees) to add to a geometric elevation e0 (degrees). Sæmundsson's formula
// R = (P/1010)(283/(273+T)) 1.02' / tan(e0 + 10.3/(e0 + 5.11)) above e0 = -1°, where it holds;
// below, where refraction cannot be observed, it falls linearly to 0 at -3°, so that apparent
// elevation stays continuous and rising with the geometric one.
double refraction_deg(double geometric_elevation_deg, const RefractionConditions& air);

struct Nutation {
  double longitude_rad;       // Δψ
  double obliquity_rad;       // Δε
  double mean_obliquity_rad;  // ε0
  double true_obliquity_rad;  // ε = ε0 + Δε
};
Nutation nutation(double jde);

// Geocentric positions, equinox and ecliptic of date.
struct SunGeocentric {
  double apparent_longitude_deg;
  double right_ascension_deg;  // apparent
  double declination_deg;      // apparent
  double distance_au;
};
SunGeocentric sun_geocentric(double jde);

struct MoonGeocentric {
  double longitude_deg;            // geometric λ (no nutation), as Meeus example 47.a quotes it
  double apparent_longitude_deg;   // λ + Δψ
  double latitude_deg;             // β
  double distance_km;              // Δ, centre to centre
  double horizontal_parallax_deg;  // π, sin π = 6378.14 km / Δ
  double right_ascension_deg;      // apparent
  double declination_deg;          // apparent
};
MoonGeocentric moon_geocentric(double jde);

// Phase angle i (degrees, Sun-Moon-Earth) and illuminated fraction k = (1 + cos i)/2,
// Meeus chapter 48, eqs. 48.2-48.4.
struct MoonPhase {
  double phase_angle_deg;
  double illuminated_fraction;
};
MoonPhase moon_phase(const SunGeocentric& sun, const MoonGeocentric& moon);

struct HorizontalPosition {
  double azimuth_deg;              // east of north, 0..360
  double elevation_deg;            // apparent: topocentric, with refraction
  double geometric_elevation_deg;  // topocentric, without refraction
};

// Topocentric horizontal position of a body at geocentric apparent (ra, dec) whose equatorial
// horizontal parallax is `parallax_deg`. `jd_ut` sets the Earth's rotation, `jde` the nutation.
HorizontalPosition horizontal_position(double right_ascension_deg, double declination_deg,
                                       double parallax_deg, double jd_ut, double jde,
                                       const Observer& observer, const RefractionConditions& air);

// Both bodies at one instant.
struct Ephemeris {
  SunGeocentric sun;
  MoonGeocentric moon;
  MoonPhase phase;
  HorizontalPosition sun_horizontal;
  HorizontalPosition moon_horizontal;
};
// ΔT from delta_t_seconds() unless `delta_t_s` is given (finite).
Ephemeris ephemeris(UtcTime t, const Observer& observer, const RefractionConditions& air,
                    double delta_t_s = std::numeric_limits<double>::quiet_NaN());

}  // namespace caligo
