// The display mapping of DESIGN.md: how real-world visibility becomes display visibility.
//
// Lights: the delivered visibility V_d = g(V). g(V) = V up to a knee, so that the 1/R² fall-off
// near threshold — which fixes the visible range — is exact and g(1) = 1; above the knee it
// compresses smoothly (C¹) toward the path's ceiling C, the most a light can deliver on that path:
//   g(V) = K + (C - K)(1 - exp(-(V - K)/(C - K)))   for V > K,  K = min(knee, C/2) (at least 1).
// One function, two ceilings: the raster ceiling comes from peak luminance and the largest raster
// profile, the calligraphic one from the beam; that is what makes the paths interchangeable.
//
// Surfaces: the illuminance tone map T_E. Identity below a knee E_k (night and NVG illuminances
// stay physically exact); above it a power law that brings E_max onto the display's E_top:
//   T_E(E) = E_k (E/E_k)^p,  p = ln(E_top/E_k) / ln(E_max/E_k).
// Koschmieder contrast is invariant under the common scale of a surface's luminance and its
// background, so surface RVR is kept.
#pragma once

#include "caligo/core/units.hpp"

namespace caligo {

inline constexpr double kDefaultVisibilityKnee = 4.0;

// g(V) for a path whose ceiling is `ceiling` (> 0). V >= 0 finite; std::invalid_argument
// otherwise. When the ceiling is below 1 no light can reach threshold on that path: g(V) is then
// min(V, ceiling) and the caller should count the light as clipped.
double threshold_keeping_map(double visibility, double ceiling,
                             double knee = kDefaultVisibilityKnee);

struct IlluminanceToneMap {
  Lux knee{100.0};         // identity below (about the illuminance of a dark overcast day)
  Lux maximum{1.3e5};      // the brightest real-world illuminance mapped (the sun at the zenith)
  Lux display_top{400.0};  // where `maximum` lands: the display's brightest surface lighting
  void validate() const;   // knee < display_top <= maximum, all finite and > 0
  [[nodiscard]] Lux operator()(Lux e) const;
};

}  // namespace caligo
