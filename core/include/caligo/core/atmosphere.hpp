// The two laws an RVR instrument uses, forward and inverse.
//
// Koschmieder (1924), for surfaces and dark objects against the horizon sky: the apparent
// contrast falls as C = C0 exp(-sigma R); an object is lost where C reaches the contrast
// threshold C_t (0.05 by WMO/ICAO convention), so R_k = -ln(C_t) / sigma. With C_t = 0.05 this is
// the meteorological optical range (MOR).
//
// Allard (1876), for lights: the illuminance at the eye from a light of intensity I toward the
// eye is E = I exp(-sigma R) / R²; a light is lost where E falls to the visual threshold E_t.
#pragma once

#include "caligo/core/units.hpp"

namespace caligo {

// WMO / ICAO contrast threshold behind the meteorological optical range.
inline constexpr double kMorContrastThreshold = 0.05;

// R_k = -ln(C_t) / sigma. sigma > 0; 0 < C_t < 1.
Metres koschmieder_range(PerMetre sigma, double contrast_threshold = kMorContrastThreshold);

// sigma_k = -ln(C_t) / R. R > 0; 0 < C_t < 1.
PerMetre koschmieder_extinction(Metres range, double contrast_threshold = kMorContrastThreshold);

// Meteorological optical range: Koschmieder's range at C_t = 0.05.
inline Metres mor_from_extinction(PerMetre sigma) {
  return koschmieder_range(sigma);
}
inline PerMetre extinction_from_mor(Metres mor) {
  return koschmieder_extinction(mor);
}

// Illuminance at the eye from a light of intensity I at distance R: E = I exp(-sigma R) / R².
Lux allard_illuminance(Candela intensity, PerMetre sigma, Metres range);

// The range R at which I exp(-sigma R) / R² = E_t. Unique, since the left side falls strictly
// with R. Closed form through the Lambert W function (see atmosphere.cpp), evaluated in
// logarithms so that every finite positive input gives a finite positive answer, to 1e-12
// relative. I > 0, E_t > 0, sigma >= 0 (sigma = 0 gives sqrt(I / E_t)). Invalid input throws
// std::invalid_argument.
Metres allard_range(Candela intensity, PerMetre sigma, Lux threshold);

// The extinction at which a light of intensity I is at threshold E_t at range R:
// sigma_a = -(1/R) ln(R² E_t / I). Not positive when even in perfectly clear air the light is
// at or below threshold at R (I/R² <= E_t): no atmosphere lets it be seen that far. R > 0, I > 0,
// E_t > 0.
PerMetre allard_extinction(Candela intensity, Metres range, Lux threshold);

}  // namespace caligo
