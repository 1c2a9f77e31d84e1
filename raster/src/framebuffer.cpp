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

namespace {

// A profile's footprint at a sub-pixel position: the Gaussian integrated over each pixel column
// and row (separable, exact at any offset), and the normalisation Σ w Ω over the whole footprint,
// outside the frame included, so that a splat loses only what falls outside.
struct Footprint {
  int x0, y0, n;
  std::vector<double> wx, wy;
  double norm = 0.0;
};

Footprint footprint(const HdrFrame& frame, double x_px, double y_px,
                    const PointSpreadProfile& profile) {
  if (!std::isfinite(x_px) || !std::isfinite(y_px)) {
    throw std::invalid_argument("splat: position must be finite");
  }
  if (!(profile.sigma_px > 0.0) || profile.radius_px < 1 || profile.radius_px > 256) {
    throw std::invalid_argument("splat: bad profile");
  }
  const int r = profile.radius_px;
  Footprint fp{static_cast<int>(std::floor(x_px)) - r,
               static_cast<int>(std::floor(y_px)) - r,
               2 * r + 1,
               {},
               {},
               0.0};
  fp.wx.resize(fp.n), fp.wy.resize(fp.n);
  for (int i = 0; i < fp.n; ++i) {
    fp.wx[i] =
        phi((fp.x0 + i + 1 - x_px) / profile.sigma_px) - phi((fp.x0 + i - x_px) / profile.sigma_px);
    fp.wy[i] =
        phi((fp.y0 + i + 1 - y_px) / profile.sigma_px) - phi((fp.y0 + i - y_px) / profile.sigma_px);
  }
  for (int j = 0; j < fp.n; ++j) {
    for (int i = 0; i < fp.n; ++i) {
      fp.norm += fp.wx[i] * fp.wy[j] * frame.pixel_solid_angle(fp.x0 + i, fp.y0 + j).value();
    }
  }
  return fp;
}

}  // namespace

double peak_luminance_per_lux(const HdrFrame& frame, double x_px, double y_px,
                              const PointSpreadProfile& profile) {
  const Footprint fp = footprint(frame, x_px, y_px, profile);
  if (!(fp.norm > 0.0)) return 0.0;
  return *std::max_element(fp.wx.begin(), fp.wx.end()) *
         *std::max_element(fp.wy.begin(), fp.wy.end()) / fp.norm;
}

Lux splat(HdrFrame& frame, double x_px, double y_px, Lux illuminance,
          const PointSpreadProfile& profile) {
  if (!std::isfinite(illuminance.value()) || illuminance.value() < 0.0) {
    throw std::invalid_argument("splat: position and illuminance must be finite, illuminance >= 0");
  }
  const Footprint fp = footprint(frame, x_px, y_px, profile);
  if (!(fp.norm > 0.0)) return Lux(0.0);
  const double a = illuminance.value() / fp.norm;  // ΔL = A w, Σ A w Ω = E
  double inside = 0.0;
  for (int j = 0; j < fp.n; ++j) {
    const int y = fp.y0 + j;
    if (y < 0 || y >= frame.height()) continue;
    for (int i = 0; i < fp.n; ++i) {
      const int x = fp.x0 + i;
      if (x < 0 || x >= frame.width()) continue;
      const double dl = a * fp.wx[i] * fp.wy[j];
      frame.at(x, y) += static_cast<float>(dl);
      inside += dl * frame.pixel_solid_angle(x, y).value();
    }
  }
  return Lux(inside);
}

}  // namespace caligo::raster
