#include "caligo/core/fog_profile.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "caligo/core/atmosphere.hpp"

namespace caligo {

std::string_view to_string(FogTransition t) {
  return t == FogTransition::linear ? "linear" : "exponential";
}

void FogProfile::validate() const {
  const auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(fog_sigma.value()) || !(fog_sigma.value() > 0.0)) {
    throw std::invalid_argument("fog profile: fog_sigma must be finite and > 0 /m");
  }
  if (!finite(top.value()) || !(top.value() > 0.0)) {
    throw std::invalid_argument("fog profile: top must be finite and > 0 m");
  }
  if (!finite(transition_m.value()) || !(transition_m.value() > 0.0)) {
    throw std::invalid_argument("fog profile: transition_m must be finite and > 0 m");
  }
  if (!finite(air_sigma.value()) || air_sigma.value() < 0.0 ||
      air_sigma.value() > fog_sigma.value()) {
    throw std::invalid_argument("fog profile: air_sigma must lie in 0..fog_sigma /m");
  }
}

FogProfile FogProfile::homogeneous(PerMetre sigma) {
  FogProfile f;
  f.fog_sigma = sigma, f.air_sigma = sigma;
  f.validate();
  return f;
}

PerMetre FogProfile::sigma_at(Metres z_m) const {
  const double z = z_m.value(), t = top.value(), s0 = fog_sigma.value(), s1 = air_sigma.value();
  if (z <= t) return fog_sigma;
  const double d = z - t, w = transition_m.value();
  if (transition == FogTransition::linear) {
    return PerMetre(d >= w ? s1 : s0 + (s1 - s0) * d / w);
  }
  return PerMetre(s1 + (s0 - s1) * std::exp(-d / w));
}

double FogProfile::column(Metres z_m) const {
  const double z = z_m.value(), t = top.value(), s0 = fog_sigma.value(), s1 = air_sigma.value();
  if (z <= t) return s0 * z;
  const double d = z - t, w = transition_m.value();
  if (transition == FogTransition::linear) {
    if (d <= w) return s0 * t + s0 * d + (s1 - s0) * d * d / (2.0 * w);
    return s0 * t + (s0 + s1) * w / 2.0 + s1 * (d - w);
  }
  // ∫ s1 + (s0 − s1) e^(−x/H) dx from 0 to d; expm1 keeps it exact for small d.
  return s0 * t + s1 * d - (s0 - s1) * w * std::expm1(-d / w);
}

double FogProfile::optical_depth(Metres z1, Metres z2, Metres length) const {
  const double l = length.value(), dz = z2.value() - z1.value();
  if (!(l >= 0.0) || !std::isfinite(l)) {
    throw std::invalid_argument("fog profile: a path length must be finite and >= 0");
  }
  if (std::fabs(dz) <= 1e-9 * std::max(1.0, l)) {
    return sigma_at(Metres((z1.value() + z2.value()) / 2.0)).value() * l;
  }
  return l * (column(z2) - column(z1)) / dz;
}

FogProfile fog_for_instrument(const FogProfile& shape, PerMetre sigma_at_instrument,
                              Metres instrument_height) {
  FogProfile f = shape;
  const double s = sigma_at_instrument.value(), z = instrument_height.value();
  const double d = z - shape.top.value(), w = shape.transition_m.value(),
               s1 = shape.air_sigma.value();
  if (d <= 0.0) {
    f.fog_sigma = sigma_at_instrument;
  } else {
    // σ(z) = s1 + (σ_fog − s1) g, g the fraction of the layer's excess left at z.
    const double g =
        shape.transition == FogTransition::linear ? std::max(0.0, 1.0 - d / w) : std::exp(-d / w);
    if (!(g > 0.0) || !(s >= s1)) {
      throw std::invalid_argument(
          "fog profile: the instrument stands in the clear air above the fog layer");
    }
    f.fog_sigma = PerMetre(s1 + (s - s1) / g);
  }
  f.validate();
  return f;
}

SlantRange slant_range_for_optical_depth(const FogProfile& fog, Metres eye_height,
                                         double depression_rad, double tau) {
  const double h = eye_height.value();
  if (!std::isfinite(h) || h < 0.0 || !std::isfinite(depression_rad) || depression_rad < 0.0 ||
      depression_rad >= kPi / 2.0 || !std::isfinite(tau) || !(tau > 0.0)) {
    throw std::invalid_argument(
        "slant range: eye height >= 0, depression in [0, 90) degrees and optical depth > 0");
  }
  const double sine = std::sin(depression_rad);
  const auto depth = [&](double s) {
    return fog.optical_depth(eye_height, Metres(h - s * sine), Metres(s));
  };
  // The ground bounds a descending line; a level one, the distance where even the clearest air
  // on it reaches τ.
  double hi = sine > 0.0 ? h / sine : tau / fog.sigma_at(eye_height).value();
  SlantRange out;
  if (sine > 0.0 && depth(hi) < tau) {
    out.range = Metres(hi), out.reaches = false;
    return out;
  }
  double lo = 0.0;
  while (hi - lo > 1e-9 * std::max(1.0, hi)) {
    const double mid = (lo + hi) / 2.0;
    (depth(mid) < tau ? lo : hi) = mid;
  }
  out.range = Metres((lo + hi) / 2.0);
  return out;
}

SlantRange slant_visual_range(const FogProfile& fog, Metres eye_height, double depression_rad) {
  return slant_range_for_optical_depth(fog, eye_height, depression_rad,
                                       -std::log(kMorContrastThreshold));
}

}  // namespace caligo
