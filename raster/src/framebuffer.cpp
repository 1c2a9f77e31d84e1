#include "caligo/raster/framebuffer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace caligo::raster {
namespace {

constexpr double kDeg = kPi / 180.0;

// Solid angle subtended at the origin by the rectangle [0, u] × [0, v] of the plane at unit
// distance, signed by the signs of u and v.
double corner(double u, double v) {
  return std::atan(u * v / std::sqrt(1.0 + u * u + v * v));
}

// The standard normal cumulative distribution.
double phi(double z) {
  return 0.5 * std::erfc(-z / std::sqrt(2.0));
}

}  // namespace

HdrFrame::HdrFrame(int width_px, int height_px, double horizontal_fov_deg, double vertical_fov_deg)
    : width_(width_px), height_(height_px) {
  if (width_px <= 0 || height_px <= 0 || width_px > 16384 || height_px > 16384) {
    throw std::invalid_argument("frame: resolution must lie in 1..16384 pixels");
  }
  if (!(horizontal_fov_deg > 0 && horizontal_fov_deg < 170) ||
      !(vertical_fov_deg > 0 && vertical_fov_deg < 170)) {
    throw std::invalid_argument("frame: fields of view must lie in (0, 170) degrees");
  }
  tan_half_h_ = std::tan(horizontal_fov_deg * kDeg / 2.0);
  tan_half_v_ = std::tan(vertical_fov_deg * kDeg / 2.0);
  luminance_.assign(static_cast<std::size_t>(width_px) * height_px, 0.0f);
}

Steradians HdrFrame::pixel_solid_angle(int x, int y) const {
  // Pixel x spans u from -tan_h + 2 tan_h x / W; row y spans v downward from +tan_v.
  const double du = 2.0 * tan_half_h_ / width_, dv = 2.0 * tan_half_v_ / height_;
  const double u0 = -tan_half_h_ + x * du, u1 = u0 + du;
  const double v1 = tan_half_v_ - y * dv, v0 = v1 - dv;
  return Steradians(corner(u1, v1) - corner(u0, v1) - corner(u1, v0) + corner(u0, v0));
}

Radians HdrFrame::pixel_angle() const {
  return Radians(2.0 * tan_half_h_ / width_);
}

Lux HdrFrame::excess_illuminance(CandelaPerM2 background) const {
  double sum = 0.0;
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      sum += (at(x, y) - background.value()) * pixel_solid_angle(x, y).value();
    }
  }
  return Lux(sum);
}

void HdrFrame::fill(CandelaPerM2 l) {
  std::fill(luminance_.begin(), luminance_.end(), static_cast<float>(l.value()));
}

ProfileSet::ProfileSet(Radians pixel_angle, Radians largest)
    : pixel_angle_rad_(pixel_angle.value()) {
  if (!(pixel_angle_rad_ > 0.0) || !std::isfinite(pixel_angle_rad_) || !(largest.value() > 0.0)) {
    throw std::invalid_argument("profiles: pixel angle and largest size must be > 0");
  }
  // Full widths at half maximum from one pixel up, in steps of √2, while within the limit.
  const double limit_px = largest.value() / pixel_angle_rad_;
  for (double fwhm = 1.0; profiles_.empty() || fwhm <= limit_px + 1e-9; fwhm *= std::sqrt(2.0)) {
    const double sigma = fwhm / 2.3548200450309493;
    profiles_.push_back({sigma, static_cast<int>(std::ceil(4.0 * sigma)) + 1});
  }
}

Radians ProfileSet::size(const PointSpreadProfile& p) const {
  return Radians(p.fwhm_px() * pixel_angle_rad_);
}

const PointSpreadProfile& ProfileSet::select(Radians angular_size) const {
  const double want = std::max(angular_size.value(), 1e-12) / pixel_angle_rad_;
  const PointSpreadProfile* best = &profiles_.front();
  for (const PointSpreadProfile& p : profiles_) {
    if (std::fabs(std::log(p.fwhm_px() / want)) < std::fabs(std::log(best->fwhm_px() / want))) {
      best = &p;
    }
  }
  return *best;
}

Lux splat(HdrFrame& frame, double x_px, double y_px, Lux illuminance,
          const PointSpreadProfile& profile) {
  if (!std::isfinite(x_px) || !std::isfinite(y_px) || !std::isfinite(illuminance.value()) ||
      illuminance.value() < 0.0) {
    throw std::invalid_argument("splat: position and illuminance must be finite, illuminance >= 0");
  }
  if (!(profile.sigma_px > 0.0) || profile.radius_px < 1 || profile.radius_px > 256) {
    throw std::invalid_argument("splat: bad profile");
  }
  const int r = profile.radius_px;
  const int x0 = static_cast<int>(std::floor(x_px)) - r,
            y0 = static_cast<int>(std::floor(y_px)) - r;
  const int n = 2 * r + 1;
  // The Gaussian integrated over each pixel column and row (separable, exact at any offset).
  std::vector<double> wx(n), wy(n);
  for (int i = 0; i < n; ++i) {
    wx[i] = phi((x0 + i + 1 - x_px) / profile.sigma_px) - phi((x0 + i - x_px) / profile.sigma_px);
    wy[i] = phi((y0 + i + 1 - y_px) / profile.sigma_px) - phi((y0 + i - y_px) / profile.sigma_px);
  }
  // Normalise over the whole footprint, outside the frame included, so that only what falls
  // outside is lost: ΔL = A w, Σ A w Ω = E.
  double norm = 0.0;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      norm += wx[i] * wy[j] * frame.pixel_solid_angle(x0 + i, y0 + j).value();
    }
  }
  if (!(norm > 0.0)) return Lux(0.0);
  const double a = illuminance.value() / norm;
  double inside = 0.0;
  for (int j = 0; j < n; ++j) {
    const int y = y0 + j;
    if (y < 0 || y >= frame.height()) continue;
    for (int i = 0; i < n; ++i) {
      const int x = x0 + i;
      if (x < 0 || x >= frame.width()) continue;
      const double dl = a * wx[i] * wy[j];
      frame.at(x, y) += static_cast<float>(dl);
      inside += dl * frame.pixel_solid_angle(x, y).value();
    }
  }
  return Lux(inside);
}

}  // namespace caligo::raster
