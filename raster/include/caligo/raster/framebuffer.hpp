// The HDR framebuffer of one display channel, in cd/m², and the lightpoint profiles that draw
// lights into it with exactly the illuminance they must deliver at the eye.
#pragma once

#include <span>
#include <vector>

#include "caligo/core/units.hpp"

namespace caligo::raster {

// Linear luminance per pixel (cd/m², row-major from the top-left), with each pixel's solid angle
// as seen from the eye for a rectilinear (pinhole) channel of the given fields of view.
class HdrFrame {
 public:
  HdrFrame(int width_px, int height_px, double horizontal_fov_deg, double vertical_fov_deg);

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] std::span<float> luminance() { return luminance_; }
  [[nodiscard]] std::span<const float> luminance() const { return luminance_; }
  [[nodiscard]] float& at(int x, int y) {
    return luminance_[static_cast<std::size_t>(y) * width_ + x];
  }
  [[nodiscard]] float at(int x, int y) const {
    return luminance_[static_cast<std::size_t>(y) * width_ + x];
  }
  // Exact solid angle of pixel (x, y): the rectangle's corners in the image plane at unit
  // distance, through Ω = Σ ± atan(uv / sqrt(1 + u² + v²)).
  [[nodiscard]] Steradians pixel_solid_angle(int x, int y) const;
  // Angular size of one pixel at the centre of the frame (radians per pixel, horizontally).
  [[nodiscard]] Radians pixel_angle() const;
  // Illuminance at the eye from everything above `background` in the frame: Σ (L - B) Ω.
  [[nodiscard]] Lux excess_illuminance(CandelaPerM2 background) const;
  void fill(CandelaPerM2 l);

 private:
  int width_, height_;
  double tan_half_h_, tan_half_v_;
  std::vector<float> luminance_;
};

// A point-spread profile: a circular Gaussian of standard deviation `sigma_px` pixels, truncated
// at `radius_px`. Its size is its full width at half maximum as an angle.
struct PointSpreadProfile {
  double sigma_px;
  int radius_px;
  [[nodiscard]] double fwhm_px() const { return 2.3548200450309493 * sigma_px; }
};

// The profiles available to a channel, from the smallest that still covers a pixel to the
// largest that stays within the raster limit of 5 arc-minutes (FAA Part 60).
class ProfileSet {
 public:
  explicit ProfileSet(Radians pixel_angle, Radians largest = arc_minutes(5.0));
  [[nodiscard]] const std::vector<PointSpreadProfile>& profiles() const { return profiles_; }
  // The profile whose size is nearest the light's angular size (never above the largest).
  [[nodiscard]] const PointSpreadProfile& select(Radians angular_size) const;
  [[nodiscard]] Radians size(const PointSpreadProfile& p) const;

 private:
  double pixel_angle_rad_;
  std::vector<PointSpreadProfile> profiles_;
};

// Adds a light at sub-pixel position (x_px, y_px) (pixel centres at integer + 0.5) that must
// deliver `illuminance` at the eye: the profile's weights, integrated over each pixel, are scaled
// so that Σ ΔL Ω over the whole footprint is exactly the illuminance; the part of the footprint
// outside the frame is lost and only that. Returns the illuminance that landed inside.
Lux splat(HdrFrame& frame, double x_px, double y_px, Lux illuminance,
          const PointSpreadProfile& profile);

// The luminance (cd/m²) that a splat of 1 lx at (x_px, y_px) adds to its brightest pixel: with
// the display's headroom above the background, the raster ceiling of that profile there.
double peak_luminance_per_lux(const HdrFrame& frame, double x_px, double y_px,
                              const PointSpreadProfile& profile);

}  // namespace caligo::raster
