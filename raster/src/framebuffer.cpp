#include "caligo/raster/framebuffer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace caligo::raster {
namespace {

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

ImagePlane ImagePlane::of(int width_px, int height_px, double horizontal_fov_deg,
                          double vertical_fov_deg) {
  if (width_px <= 0 || height_px <= 0 || width_px > 16384 || height_px > 16384) {
    throw std::invalid_argument("frame: resolution must lie in 1..16384 pixels");
  }
  if (!(horizontal_fov_deg > 0 && horizontal_fov_deg < 170) ||
      !(vertical_fov_deg > 0 && vertical_fov_deg < 170)) {
    throw std::invalid_argument("frame: fields of view must lie in (0, 170) degrees");
  }
  return {width_px, height_px, std::tan(horizontal_fov_deg * kDeg / 2.0),
          std::tan(vertical_fov_deg * kDeg / 2.0)};
}

HdrFrame::HdrFrame(int width_px, int height_px, double horizontal_fov_deg, double vertical_fov_deg)
    : width_(width_px), height_(height_px) {
  const ImagePlane plane =
      ImagePlane::of(width_px, height_px, horizontal_fov_deg, vertical_fov_deg);
  tan_half_h_ = plane.tan_half_horizontal;
  tan_half_v_ = plane.tan_half_vertical;
  luminance_.assign(static_cast<std::size_t>(width_px) * height_px, 0.0f);
}

Steradians ImagePlane::pixel_solid_angle(int x, int y) const {
  // Pixel x spans u from -tan_h + 2 tan_h x / W; row y spans v downward from +tan_v.
  const double du = 2.0 * tan_half_horizontal / width_px, dv = 2.0 * tan_half_vertical / height_px;
  const double u0 = -tan_half_horizontal + x * du, u1 = u0 + du;
  const double v1 = tan_half_vertical - y * dv, v0 = v1 - dv;
  return Steradians(corner(u1, v1) - corner(u0, v1) - corner(u1, v0) + corner(u0, v0));
}

Radians ImagePlane::pixel_angle() const {
  return Radians(2.0 * tan_half_horizontal / width_px);
}

Lux HdrFrame::excess_illuminance(CandelaPerM2 background) const {
  // Each pixel's solid angle from the corner function on the (W + 1) × (H + 1) grid of pixel
  // corners, a row at a time: one atan per corner rather than four per pixel.
  const double du = 2.0 * tan_half_h_ / width_, dv = 2.0 * tan_half_v_ / height_;
  std::vector<double> above(width_ + 1), below(width_ + 1);
  const auto corner_row = [&](int y, std::vector<double>& row) {
    const double v = tan_half_v_ - y * dv;
    for (int x = 0; x <= width_; ++x) row[x] = corner(-tan_half_h_ + x * du, v);
  };
  corner_row(0, above);
  double sum = 0.0;
  for (int y = 0; y < height_; ++y) {
    corner_row(y + 1, below);
    const float* l = &luminance_[static_cast<std::size_t>(y) * width_];
    for (int x = 0; x < width_; ++x) {
      const double omega = above[x + 1] - above[x] - below[x + 1] + below[x];
      sum += (l[x] - background.value()) * omega;
    }
    std::swap(above, below);
  }
  return Lux(sum);
}

void HdrFrame::fill(CandelaPerM2 l) {
  std::fill(luminance_.begin(), luminance_.end(), static_cast<float>(l.value()));
  clear_colour();
}

void HdrFrame::scale(float k) {
  for (float& v : luminance_) v *= k;
  const auto w = static_cast<std::size_t>(width_);
  for (std::size_t y = 0; y < row_colour_.size(); ++y) {
    if (row_colour_[y] == 0) continue;
    for (std::size_t x = y * w; x < (y + 1) * w; ++x) chroma_x_[x] *= k, chroma_z_[x] *= k;
  }
}

Chroma Chroma::of(Chromaticity c) {
  const glm::dvec3 xyz = xyz_of(c), white = chroma_white();
  return {static_cast<float>(xyz.x - white.x), static_cast<float>(xyz.z - white.z)};
}

void HdrFrame::mark_rows(int y0, int y1) {
  if (chroma_x_.empty()) {
    chroma_x_.assign(luminance_.size(), 0.0f);
    chroma_z_.assign(luminance_.size(), 0.0f);
    row_colour_.assign(static_cast<std::size_t>(height_), 0);
  }
  for (int y = std::max(y0, 0); y < std::min(y1, height_); ++y) {
    std::uint8_t& flag = row_colour_[static_cast<std::size_t>(y)];
    if (flag == 0) flag = 1, ++coloured_rows_;
  }
}

std::span<float> HdrFrame::chroma_x_for_rows(int y0, int y1) {
  mark_rows(y0, y1);
  return chroma_x_;
}

std::span<float> HdrFrame::chroma_z_for_rows(int y0, int y1) {
  mark_rows(y0, y1);
  return chroma_z_;
}

void HdrFrame::clear_colour() {
  if (coloured_rows_ == 0) return;
  const auto w = static_cast<std::size_t>(width_);
  for (std::size_t y = 0; y < row_colour_.size(); ++y) {
    if (row_colour_[y] == 0) continue;
    std::fill_n(chroma_x_.begin() + static_cast<std::ptrdiff_t>(y * w), w, 0.0f);
    std::fill_n(chroma_z_.begin() + static_cast<std::ptrdiff_t>(y * w), w, 0.0f);
    row_colour_[y] = 0;
  }
  coloured_rows_ = 0;
}

void HdrFrame::tristimulus_xz(std::span<float> x, std::span<float> z) const {
  if (x.size() != luminance_.size() || z.size() != luminance_.size()) {
    throw std::invalid_argument("frame: the X and Z planes must have the frame's size");
  }
  const glm::dvec3 white = chroma_white();
  const auto wx = static_cast<float>(white.x), wz = static_cast<float>(white.z);
  const auto w = static_cast<std::size_t>(width_);
  for (std::size_t y = 0; y < static_cast<std::size_t>(height_); ++y) {
    const bool coloured = row_has_colour(static_cast<int>(y));
    for (std::size_t i = y * w; i < (y + 1) * w; ++i) {
      x[i] = luminance_[i] * wx + (coloured ? chroma_x_[i] : 0.0f);
      z[i] = luminance_[i] * wz + (coloured ? chroma_z_[i] : 0.0f);
    }
  }
}

std::array<double, 3> HdrFrame::xyz_at(int x, int y) const {
  const std::size_t i = static_cast<std::size_t>(y) * width_ + x;
  const double l = luminance_[i];
  const glm::dvec3 white = chroma_white();
  const bool coloured = row_has_colour(y);
  return {l * white.x + (coloured ? chroma_x_[i] : 0.0), l,
          l * white.z + (coloured ? chroma_z_[i] : 0.0)};
}

PointSpreadProfile::PointSpreadProfile(double sigma_px, int radius_px)
    : sigma_(sigma_px), radius_(radius_px) {
  if (!std::isfinite(sigma_px) || !(sigma_px > 0.0) || radius_px < 1 || radius_px > 256) {
    throw std::invalid_argument("profile: sigma must be finite and > 0, radius in 1..256 pixels");
  }
  const int n = footprint_px();
  table_.resize(static_cast<std::size_t>(kPhases + 1) * stride());
  for (int k = 0; k <= kPhases; ++k) {
    double* row = &table_[static_cast<std::size_t>(k) * stride()];
    // The first column's left edge, in pixels from the light.
    const double c = -radius_px - static_cast<double>(k) / kPhases;
    double s0 = 0.0, s1 = 0.0, s2 = 0.0;
    for (int i = 0; i < n; ++i) {
      const double w = phi((c + i + 1) / sigma_px) - phi((c + i) / sigma_px);
      row[i] = w;
      s0 += w, s1 += w * i, s2 += w * i * i;
    }
    row[n] = s0, row[n + 1] = s1, row[n + 2] = s2;
  }
}

ProfileSet::ProfileSet(const ImagePlane& frame, Radians largest)
    : pixel_angle_rad_(frame.pixel_angle().value()) {
  if (!(pixel_angle_rad_ > 0.0) || !std::isfinite(pixel_angle_rad_) || !(largest.value() > 0.0)) {
    throw std::invalid_argument("profiles: pixel angle and largest size must be > 0");
  }
  // Full widths at half maximum from one pixel up, in steps of √2, while within the limit.
  const double limit_px = largest.value() / pixel_angle_rad_;
  for (double fwhm = 1.0; profiles_.empty() || fwhm <= limit_px + 1e-9; fwhm *= std::sqrt(2.0)) {
    const double sigma = fwhm / 2.3548200450309493;
    profiles_.emplace_back(sigma, static_cast<int>(std::ceil(4.0 * sigma)) + 1);
  }
  for (const PointSpreadProfile& p : profiles_) {
    centre_peak_per_lux_.push_back(
        peak_luminance_per_lux(frame, frame.width_px / 2 + 0.5, frame.height_px / 2 + 0.5, p));
  }
}

double ProfileSet::centre_peak_luminance_per_lux(const PointSpreadProfile& p) const {
  for (std::size_t k = 0; k < profiles_.size(); ++k) {
    if (&profiles_[k] == &p) return centre_peak_per_lux_[k];
  }
  throw std::invalid_argument("profiles: not a profile of this set");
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

// dst[j · stride + i] += wy[j] ax[i] for `rows` rows and `cols` columns. Single multiplies and
// adds (no fused multiply-add), so every clone gives the same bits.
[[gnu::target_clones("avx2", "default")]] void add_rows(float* dst, int stride, const float* ax,
                                                        const double* wy, int cols, int rows) {
  for (int j = 0; j < rows; ++j) {
    const auto w = static_cast<float>(wy[j]);
    float* row = dst + static_cast<std::ptrdiff_t>(j) * stride;
    for (int i = 0; i < cols; ++i) row[i] += w * ax[i];
  }
}

// A profile's footprint at a sub-pixel position: the Gaussian integrated over each pixel column
// and row (separable, exact at any offset), and the normalisation N = Σ w Ω over the whole
// footprint, outside the frame included, so that a splat loses only what falls outside.
//
// N without a pass over the pixels: a pixel's solid angle is the integral over it of the density
// f(u, v) = (1 + u² + v²)^(-3/2) of the image plane at unit distance. Expanding f to second
// order about the light's position, Σ w Ω splits into the products of per-axis moments of the
// weights (Σ w ∫Δu^k du over each column, likewise for rows), k = 0, 1, 2. The third-order
// remainder is below 1e-6 relative for any footprint under 1° (r Δu < 0.02 rad): far inside the
// 0.5 % the energy must hold, and the same formula restricted to the pixels inside the frame
// gives the illuminance that landed.
class Footprint {
 public:
  Footprint(const ImagePlane& frame, double x_px, double y_px, const PointSpreadProfile& profile) {
    if (!std::isfinite(x_px) || !std::isfinite(y_px)) {
      throw std::invalid_argument("splat: position must be finite");
    }
    // Positions beyond any frame would overflow the pixel indices: nothing of them lands.
    if (std::fabs(x_px) > 1e6 || std::fabs(y_px) > 1e6) return;
    const int r = profile.radius_px();
    n_ = profile.footprint_px();
    const double fx = std::floor(x_px), fy = std::floor(y_px);
    x0_ = static_cast<int>(fx) - r;
    y0_ = static_cast<int>(fy) - r;
    if (n_ > kSmall) heap_.resize(2 * static_cast<std::size_t>(n_));
    wx_ = n_ > kSmall ? heap_.data() : small_.data();
    wy_ = wx_ + n_;
    interpolate(profile, x_px - fx, wx_, sx_);
    interpolate(profile, y_px - fy, wy_, sy_);
    // Columns and rows of the footprint inside the frame.
    i0_ = std::clamp(-x0_, 0, n_), i1_ = std::clamp(frame.width_px - x0_, i0_, n_);
    j0_ = std::clamp(-y0_, 0, n_), j1_ = std::clamp(frame.height_px - y0_, j0_, n_);

    // The image plane: u to the right, v up, one pixel du × dv.
    du_ = 2.0 * frame.tan_half_horizontal / frame.width_px;
    dv_ = 2.0 * frame.tan_half_vertical / frame.height_px;
    const double u = -frame.tan_half_horizontal + x_px * du_;
    const double v = frame.tan_half_vertical - y_px * dv_;
    const double s = 1.0 + u * u + v * v;
    const double rs = 1.0 / std::sqrt(s), inv_s = rs * rs;  // one sqrt and one divide
    const double f = inv_s * rs, f5 = f * inv_s, f7 = f5 * inv_s;
    f_ = f;
    fu_ = -3.0 * u * f5, fv_ = -3.0 * v * f5;
    fuu_ = -3.0 * f5 + 15.0 * u * u * f7;
    fvv_ = -3.0 * f5 + 15.0 * v * v * f7;
    fuv_ = 15.0 * u * v * f7;
    x_px_ = x_px, y_px_ = y_px;
    norm_ = weighted_solid_angle(0, n_, 0, n_);
  }
  Footprint(const Footprint&) = delete;
  Footprint& operator=(const Footprint&) = delete;

  [[nodiscard]] double norm() const { return norm_; }
  [[nodiscard]] double peak_weight() const {
    if (n_ == 0) return 0.0;
    return *std::max_element(wx_, wx_ + n_) * *std::max_element(wy_, wy_ + n_);
  }

  // Adds a · w to every pixel inside; returns Σ a w Ω over them. The increments are formed in
  // single precision, the frame's own: a · wx once per column, times wy per row.
  // A colour adds the same increments times its chroma to the chroma planes.
  double add(HdrFrame& frame, double a, Chroma chroma) const {
    const std::span<float> l = frame.luminance();
    std::array<float, kSmall> small;
    std::vector<float> heap;
    float* ax = small.data();
    if (n_ > kSmall) heap.resize(n_), ax = heap.data();
    for (int i = i0_; i < i1_; ++i) ax[i] = column(a, i);
    if (i0_ < i1_ && j0_ < j1_) {
      const std::size_t first = static_cast<std::size_t>(y0_ + j0_) * frame.width() + (x0_ + i0_);
      add_rows(&l[first], frame.width(), ax + i0_, wy_ + j0_, i1_ - i0_, j1_ - j0_);
      if (!chroma.neutral()) {
        const int r0 = y0_ + j0_, r1 = y0_ + j1_;
        for (const auto& [plane, k] : {std::pair{frame.chroma_x_for_rows(r0, r1), chroma.x},
                                       std::pair{frame.chroma_z_for_rows(r0, r1), chroma.z}}) {
          if (k == 0.0f) continue;
          std::array<float, kSmall> small_k;
          std::vector<float> heap_k;
          float* kx = small_k.data();
          if (n_ > kSmall) heap_k.resize(n_), kx = heap_k.data();
          for (int i = i0_; i < i1_; ++i) kx[i] = ax[i] * k;
          add_rows(&plane[first], frame.width(), kx + i0_, wy_ + j0_, i1_ - i0_, j1_ - j0_);
        }
      }
    }
    return landed(a);
  }

  // The same increments, for a renderer that adds them itself.
  void increments(double a, SplatFootprint& out) const {
    out.x0 = x0_ + i0_, out.y0 = y0_ + j0_;
    out.column.clear(), out.row.clear();
    if (!(i0_ < i1_ && j0_ < j1_)) return;
    for (int i = i0_; i < i1_; ++i) out.column.push_back(column(a, i));
    for (int j = j0_; j < j1_; ++j) out.row.push_back(static_cast<float>(wy_[j]));
    out.landed = Lux(landed(a));
  }

 private:
  static constexpr int kSmall = 64;

  [[nodiscard]] float column(double a, int i) const { return static_cast<float>(a * wx_[i]); }
  [[nodiscard]] double landed(double a) const {
    if (i0_ == 0 && i1_ == n_ && j0_ == 0 && j1_ == n_) return a * norm_;
    return a * weighted_solid_angle(i0_, i1_, j0_, j1_);
  }

  // The weights and their sums Σ w i^k at sub-pixel phase `f` in [0, 1), between table phases.
  static void interpolate(const PointSpreadProfile& p, double f, double* w, double* sums) {
    const double t = f * PointSpreadProfile::kPhases;
    const int k = std::min(static_cast<int>(t), PointSpreadProfile::kPhases - 1);
    const double b = t - k, a = 1.0 - b;
    const double* lo = p.phase(k);
    const double* hi = lo + p.stride();
    const int n = p.footprint_px();
    for (int i = 0; i < n; ++i) w[i] = a * lo[i] + b * hi[i];
    for (int m = 0; m < 3; ++m) sums[m] = a * lo[n + m] + b * hi[n + m];
  }

  // Σ w Ω over columns [i0, i1) and rows [j0, j1), from the second-order expansion of f.
  [[nodiscard]] double weighted_solid_angle(int i0, int i1, int j0, int j1) const {
    if (i0 >= i1 || j0 >= j1) return 0.0;
    // Per axis, in pixels from the light: Σ w ∫ t^k dt over each cell, k = 0, 1, 2.
    // With the cell [c + k, c + k + 1], c the first edge: ∫t dt = c + k + 1/2 and
    // ∫t² dt = (c + k)² + (c + k) + 1/3, so the moments follow from S_m = Σ w k^m.
    const auto moments = [this](const double* w, const double* all, int k0, int k1, double c,
                                double* m) {
      double s0 = 0.0, s1 = 0.0, s2 = 0.0;
      if (k0 == 0 && k1 == n_) {
        s0 = all[0], s1 = all[1], s2 = all[2];
      } else {
        for (int k = k0; k < k1; ++k) s0 += w[k], s1 += w[k] * k, s2 += w[k] * k * k;
      }
      m[0] = s0;
      m[1] = (c + 0.5) * s0 + s1;
      m[2] = (c * c + c + 1.0 / 3.0) * s0 + (2.0 * c + 1.0) * s1 + s2;
    };
    double mx[3], my[3];
    moments(wx_, sx_, i0, i1, x0_ - x_px_, mx);
    moments(wy_, sy_, j0, j1, y0_ - y_px_, my);
    // To the image plane: Δu = t du; Δv = -t dv (rows count downward).
    const double ux[3] = {mx[0] * du_, mx[1] * du_ * du_, mx[2] * du_ * du_ * du_};
    const double vy[3] = {my[0] * dv_, -my[1] * dv_ * dv_, my[2] * dv_ * dv_ * dv_};
    return f_ * ux[0] * vy[0] + fu_ * ux[1] * vy[0] + fv_ * ux[0] * vy[1] +
           0.5 * fuu_ * ux[2] * vy[0] + fuv_ * ux[1] * vy[1] + 0.5 * fvv_ * ux[0] * vy[2];
  }

  int n_ = 0, x0_ = 0, y0_ = 0, i0_ = 0, i1_ = 0, j0_ = 0, j1_ = 0;
  double x_px_ = 0.0, y_px_ = 0.0, du_ = 0.0, dv_ = 0.0;
  double f_ = 0.0, fu_ = 0.0, fv_ = 0.0, fuu_ = 0.0, fvv_ = 0.0, fuv_ = 0.0;
  double norm_ = 0.0;
  double sx_[3] = {0, 0, 0}, sy_[3] = {0, 0, 0};
  double* wx_ = nullptr;
  double* wy_ = nullptr;
  std::array<double, 2 * kSmall> small_;
  std::vector<double> heap_;
};

}  // namespace

double peak_luminance_per_lux(const ImagePlane& frame, double x_px, double y_px,
                              const PointSpreadProfile& profile) {
  const Footprint fp(frame, x_px, y_px, profile);
  if (!(fp.norm() > 0.0)) return 0.0;
  return fp.peak_weight() / fp.norm();
}

Lux splat(HdrFrame& frame, double x_px, double y_px, Lux illuminance,
          const PointSpreadProfile& profile, Chroma chroma) {
  if (!std::isfinite(illuminance.value()) || illuminance.value() < 0.0) {
    throw std::invalid_argument("splat: position and illuminance must be finite, illuminance >= 0");
  }
  const Footprint fp(frame.plane(), x_px, y_px, profile);
  if (!(fp.norm() > 0.0)) return Lux(0.0);
  return Lux(fp.add(frame, illuminance.value() / fp.norm(), chroma));  // ΔL = A w, Σ A w Ω = E
}

SplatFootprint splat_footprint(const ImagePlane& plane, double x_px, double y_px, Lux illuminance,
                               const PointSpreadProfile& profile) {
  if (!std::isfinite(illuminance.value()) || illuminance.value() < 0.0) {
    throw std::invalid_argument("splat: position and illuminance must be finite, illuminance >= 0");
  }
  SplatFootprint out;
  const Footprint fp(plane, x_px, y_px, profile);
  if (fp.norm() > 0.0) fp.increments(illuminance.value() / fp.norm(), out);
  return out;
}

}  // namespace caligo::raster
