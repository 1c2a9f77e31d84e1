#include "caligo/raster/light_target.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "caligo/core/display_mapping.hpp"

namespace caligo::raster {

RasterLightTarget raster_light_target(double v, Radians size, CandelaPerM2 background,
                                      const ThresholdModel& threshold, const ProfileSet& profiles,
                                      const HdrFrame& frame, const Eotf& eotf, double knee) {
  if (!std::isfinite(v) || v < 0.0) {
    throw std::invalid_argument("raster light: visibility ratio must be finite and >= 0");
  }
  RasterLightTarget t;
  t.profile = &profiles.select(size);
  t.display_threshold = threshold.threshold(background, size);
  // The brightest pixel of a unit-illuminance splat centred on a pixel at the frame centre.
  const int cx = frame.width() / 2, cy = frame.height() / 2;
  const double s = t.profile->sigma_px;
  const double w_centre = std::pow(std::erf(0.5 / (s * std::sqrt(2.0))), 2.0);
  double norm = 0.0;
  const int r = t.profile->radius_px;
  for (int j = -r; j <= r; ++j) {
    const double wy = 0.5 * (std::erf((j + 0.5) / (s * std::sqrt(2.0))) -
                             std::erf((j - 0.5) / (s * std::sqrt(2.0))));
    for (int i = -r; i <= r; ++i) {
      const double wx = 0.5 * (std::erf((i + 0.5) / (s * std::sqrt(2.0))) -
                               std::erf((i - 0.5) / (s * std::sqrt(2.0))));
      norm += wx * wy * frame.pixel_solid_angle(cx + i, cy + j).value();
    }
  }
  const double peak_per_lux = w_centre / norm;  // cd/m² at the brightest pixel per lx
  const double room = std::max(0.0, eotf.peak().value() - background.value());
  t.ceiling = room / peak_per_lux / t.display_threshold.value();
  t.visibility = t.ceiling > 0.0 ? threshold_keeping_map(v, t.ceiling, knee) : 0.0;
  t.clipped = t.ceiling < v;
  t.illuminance = t.display_threshold * t.visibility;
  return t;
}

}  // namespace caligo::raster
