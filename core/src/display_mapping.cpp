#include "caligo/core/display_mapping.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace caligo {

double threshold_keeping_map(double v, double ceiling, double knee) {
  if (!std::isfinite(v) || v < 0.0) {
    throw std::invalid_argument("display mapping: visibility ratio must be finite and >= 0");
  }
  if (!std::isfinite(ceiling) || !(ceiling > 0.0)) {
    throw std::invalid_argument("display mapping: ceiling must be finite and > 0");
  }
  if (!std::isfinite(knee) || knee < 1.0) {
    throw std::invalid_argument("display mapping: knee must be finite and >= 1");
  }
  if (ceiling < 1.0) return std::min(v, ceiling);  // threshold out of reach on this path
  const double k = std::max(1.0, std::min(knee, ceiling / 2.0));
  if (v <= k) return v;
  const double room = ceiling - k;
  return k + room * -std::expm1(-(v - k) / room);
}

void IlluminanceToneMap::validate() const {
  const auto ok = [](Lux e) { return std::isfinite(e.value()) && e.value() > 0.0; };
  if (!ok(knee) || !ok(maximum) || !ok(display_top) || !(knee < display_top) ||
      !(display_top <= maximum)) {
    throw std::invalid_argument(
        "illuminance tone map: need 0 < knee < display top <= maximum, all finite");
  }
}

Lux IlluminanceToneMap::operator()(Lux e) const {
  if (!std::isfinite(e.value()) || e.value() < 0.0) {
    throw std::invalid_argument("illuminance tone map: illuminance must be finite and >= 0");
  }
  if (e <= knee) return e;
  const double p = std::log(display_top / knee) / std::log(maximum / knee);
  return Lux(knee.value() * std::pow(e / knee, p));
}

}  // namespace caligo
