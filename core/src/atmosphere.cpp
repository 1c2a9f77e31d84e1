#include "caligo/core/atmosphere.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace caligo {
namespace {

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}

bool positive_finite(double v) {
  return std::isfinite(v) && v > 0.0;
}

// Solves w + ln w = y for w > 0 (so w e^w = e^y: w = W0(e^y), the principal Lambert W of a
// positive argument given by its logarithm). Newton's method on t = ln w, where
// h(t) = e^t + t - y is convex and increasing on the whole real line: from any start the first
// step lands at or above the root and the iterates then fall monotonically onto it, so there is
// no domain to leave and no overshoot to guard against.
double lambert_w_of_exp(double y) {
  // Start near the root: w ≈ e^y for small w, w ≈ y - ln y for large y.
  double t = y < 1.0 ? y : std::log(y - std::log(y));
  for (int i = 0; i < 100; ++i) {
    const double w = std::exp(t);
    const double step = (w + t - y) / (w + 1.0);
    t -= step;
    if (std::fabs(step) <= 1e-14 * std::fmax(1.0, std::fabs(t))) break;
  }
  return t;  // ln w
}

}  // namespace

Metres koschmieder_range(PerMetre sigma, double contrast_threshold) {
  require(positive_finite(sigma.value()), "koschmieder_range: sigma must be finite and > 0");
  require(contrast_threshold > 0.0 && contrast_threshold < 1.0,
          "koschmieder_range: contrast threshold must lie in (0, 1)");
  return Metres(-std::log(contrast_threshold) / sigma.value());
}

PerMetre koschmieder_extinction(Metres range, double contrast_threshold) {
  require(positive_finite(range.value()), "koschmieder_extinction: range must be finite and > 0");
  require(contrast_threshold > 0.0 && contrast_threshold < 1.0,
          "koschmieder_extinction: contrast threshold must lie in (0, 1)");
  return PerMetre(-std::log(contrast_threshold) / range.value());
}

Lux allard_illuminance(Candela intensity, PerMetre sigma, Metres range) {
  require(std::isfinite(intensity.value()) && intensity.value() >= 0.0,
          "allard_illuminance: intensity must be finite and >= 0");
  require(std::isfinite(sigma.value()) && sigma.value() >= 0.0,
          "allard_illuminance: sigma must be finite and >= 0");
  require(positive_finite(range.value()), "allard_illuminance: range must be finite and > 0");
  const double r = range.value();
  return Lux(intensity.value() * std::exp(-sigma.value() * r) / (r * r));
}

// I exp(-sigma R) / R² = E_t  ⇔  sigma R + 2 ln R = ln(I/E_t).
// With u = sigma R / 2:  u + ln u = ln(I/E_t)/2 + ln(sigma/2), so u = W(sigma/2 · sqrt(I/E_t)) and
// R = 2u / sigma. Everything stays in logarithms: ln R = ln 2 + ln u - ln sigma.
Metres allard_range(Candela intensity, PerMetre sigma, Lux threshold) {
  require(positive_finite(intensity.value()), "allard_range: intensity must be finite and > 0");
  require(positive_finite(threshold.value()), "allard_range: threshold must be finite and > 0");
  require(std::isfinite(sigma.value()) && sigma.value() >= 0.0,
          "allard_range: sigma must be finite and >= 0");
  const double half_log_ratio = 0.5 * (std::log(intensity.value()) - std::log(threshold.value()));
  if (sigma.value() == 0.0) return Metres(std::exp(half_log_ratio));
  const double log_sigma = std::log(sigma.value());
  const double log_u = lambert_w_of_exp(half_log_ratio + log_sigma - std::log(2.0));
  return Metres(std::exp(std::log(2.0) + log_u - log_sigma));
}

PerMetre allard_extinction(Candela intensity, Metres range, Lux threshold) {
  require(positive_finite(intensity.value()),
          "allard_extinction: intensity must be finite and > 0");
  require(positive_finite(range.value()), "allard_extinction: range must be finite and > 0");
  require(positive_finite(threshold.value()),
          "allard_extinction: threshold must be finite and > 0");
  const double r = range.value();
  // ln(R² E_t / I) in sums of logs, so no product under- or overflows.
  return PerMetre(-(2.0 * std::log(r) + std::log(threshold.value()) - std::log(intensity.value())) /
                  r);
}

}  // namespace caligo
