// Fog with height: a ground-fog layer of constant extinction up to its top, then a transition to
// the clearer air above — the vertical structure a pilot on the approach looks through (the RVR
// instrument, 2.5 m above the runway, measures only the bottom of it). Heights in metres above the
// ground plane (the runway).
//
//   σ(z) = σ_fog                                   z <= top (and below the ground, for lights set
//                                                  into it)
//   linear:       σ_fog + (σ_air − σ_fog) (z − top) / T    for top < z < top + T, then σ_air
//   exponential:  σ_air + (σ_fog − σ_air) e^(−(z − top)/H) for z > top
//
// The exponential form is the one Heaps & Johnson use for the aerosol extinction of the lowest
// kilometre above a layer top (ARL-SR-0385, 2017); the linear one is a bounded transition that
// reaches clear air at a known height. Along a straight line the optical depth is closed form:
// with the column C(z) = ∫₀^z σ(z′) dz′, the line from height z1 to z2 of length L has
// τ = L (C(z2) − C(z1)) / (z2 − z1), and σ(z1) L when level. A homogeneous atmosphere is the
// profile with σ_air = σ_fog.
#pragma once

#include <string_view>

#include "caligo/core/units.hpp"

namespace caligo {

enum class FogTransition { linear, exponential };
std::string_view to_string(FogTransition t);

struct FogProfile {
  PerMetre fog_sigma{0.0};  // in the layer (> 0)
  Metres top{30.0};         // the layer's top above the ground (> 0)
  FogTransition transition = FogTransition::exponential;
  Metres transition_m{10.0};  // T (linear: the transition's depth) or H (exponential: its scale)
  PerMetre air_sigma{0.0};    // above (>= 0, at most σ_fog)
  void validate() const;      // std::invalid_argument naming the field

  // One σ at every height.
  static FogProfile homogeneous(PerMetre sigma);

  [[nodiscard]] PerMetre sigma_at(Metres z) const;
  // C(z) = ∫₀^z σ dz′ (1, the optical depth of a vertical column from the ground to z).
  [[nodiscard]] double column(Metres z) const;
  // τ along the straight line between heights z1 and z2, `length` apart (length >= |z2 − z1|).
  [[nodiscard]] double optical_depth(Metres z1, Metres z2, Metres length) const;
};

// The profile whose σ at the instrument's height is `sigma_at_instrument` (what the RVR setting
// fixes there), with `shape`'s top, transition and σ_air: σ_fog is solved for (when the instrument
// stands above the top, inside the transition); std::invalid_argument when no σ_fog >= σ_air gives
// it (the instrument in clear air above the transition).
FogProfile fog_for_instrument(const FogProfile& shape, PerMetre sigma_at_instrument,
                              Metres instrument_height = Metres(2.5));

// Along a line of sight from an eye at `eye_height` looking down at `depression_rad` (> 0) below
// the horizontal (0: level), the distance at which the optical depth reaches `tau` (> 0), as far
// as the line reaches the ground (the distance to the ground when τ stays below `tau` until
// there; `reaches` false then). Bisection on the closed-form τ, to 1e-9 m.
struct SlantRange {
  Metres range{0.0};
  bool reaches = true;
};
SlantRange slant_range_for_optical_depth(const FogProfile& fog, Metres eye_height,
                                         double depression_rad, double tau);

// The slant visual range of a black object (Koschmieder, C_t = 0.05: τ = −ln 0.05).
SlantRange slant_visual_range(const FogProfile& fog, Metres eye_height, double depression_rad);

}  // namespace caligo
