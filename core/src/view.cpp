#include "caligo/core/view.hpp"

#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace caligo {
namespace {

// v turned by `angle` about the unit axis k (Rodrigues): v cos θ + (k × v) sin θ + k (k·v)(1 - cos
// θ).
glm::dvec3 rotated(const glm::dvec3& v, const glm::dvec3& k, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return v * c + glm::cross(k, v) * s + k * glm::dot(k, v) * (1.0 - c);
}

ViewBasis basis_from(double heading_deg, double pitch_deg, double roll_deg) {
  const double h = heading_deg * kDeg, p = pitch_deg * kDeg;
  ViewBasis b;
  b.forward = {std::cos(p) * std::sin(h), std::cos(p) * std::cos(h), std::sin(p)};
  b.right = {std::cos(h), -std::sin(h), 0.0};
  b.up = glm::cross(b.right, b.forward);
  // Roll turns right and up about forward (right wing down = right axis dips).
  b.right = rotated(b.right, b.forward, roll_deg * kDeg);
  b.up = rotated(b.up, b.forward, roll_deg * kDeg);
  return b;
}

}  // namespace

void Channel::validate() const {
  const auto require = [&](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument("channel '" + name + "': " + what);
  };
  require(std::isfinite(horizontal_fov_deg) && horizontal_fov_deg > 0 && horizontal_fov_deg < 170,
          "horizontal field of view must lie in (0, 170) degrees");
  require(std::isfinite(vertical_fov_deg) && vertical_fov_deg > 0 && vertical_fov_deg < 170,
          "vertical field of view must lie in (0, 170) degrees");
  require(width_px > 0 && width_px <= 16384 && height_px > 0 && height_px <= 16384,
          "resolution must lie in 1..16384 pixels");
  require(std::isfinite(yaw_offset_deg) && std::fabs(yaw_offset_deg) <= 180,
          "yaw offset must lie within ±180 degrees");
  require(std::isfinite(pitch_offset_deg) && std::fabs(pitch_offset_deg) <= 90,
          "pitch offset must lie within ±90 degrees");
  require(std::isfinite(calligraphic_budget_s) && calligraphic_budget_s >= 0 &&
              calligraphic_budget_s <= 0.1,
          "calligraphic budget must lie in 0..0.1 s");
}

std::vector<Channel> side_by_side_channels(int count, double fov_deg) {
  if (count < 1 || count > 16) throw std::invalid_argument("channel count must lie in 1..16");
  std::vector<Channel> channels;
  for (int i = 0; i < count; ++i) {
    Channel c;
    c.name = count == 1 ? "centre" : "channel " + std::to_string(i + 1);
    c.horizontal_fov_deg = fov_deg;
    c.vertical_fov_deg =
        2.0 * std::atan(std::tan(fov_deg * kDeg / 2.0) * c.height_px / c.width_px) / kDeg;
    c.yaw_offset_deg = (i - (count - 1) / 2.0) * fov_deg;
    channels.push_back(c);
  }
  return channels;
}

ViewBasis eye_basis(const EyePoint& eye) {
  return basis_from(eye.heading_deg, eye.pitch_deg, eye.roll_deg);
}

ViewBasis channel_basis(const EyePoint& eye, const Channel& channel) {
  // Offsets are applied in the eye frame: yaw about the eye's up, then pitch about its right.
  ViewBasis b = eye_basis(eye);
  b.forward = rotated(b.forward, b.up, -channel.yaw_offset_deg * kDeg);
  b.right = rotated(b.right, b.up, -channel.yaw_offset_deg * kDeg);
  b.forward = rotated(b.forward, b.right, channel.pitch_offset_deg * kDeg);
  b.up = rotated(b.up, b.right, channel.pitch_offset_deg * kDeg);
  return b;
}

ScreenPoint project(const ViewBasis& v, const Channel& c, const EyePoint& eye, double east_m,
                    double north_m, double up_m) {
  const glm::dvec3 d{east_m - eye.east_m, north_m - eye.north_m, up_m - eye.up_m};
  const double z = glm::dot(d, v.forward);
  ScreenPoint s;
  if (!(z > 1e-3)) return s;
  const double x = glm::dot(d, v.right) / z;
  const double y = glm::dot(d, v.up) / z;
  const double nx = x / std::tan(c.horizontal_fov_deg * kDeg / 2.0);
  const double ny = y / std::tan(c.vertical_fov_deg * kDeg / 2.0);
  s.inside = std::fabs(nx) <= 1.0 && std::fabs(ny) <= 1.0;
  s.x_px = (nx + 1.0) / 2.0 * c.width_px;
  s.y_px = (1.0 - ny) / 2.0 * c.height_px;
  s.centrality = nx * nx + ny * ny;
  return s;
}

EyePoint eye_on_approach(const RunwayEnd& end, Metres before_threshold) {
  const double l = before_threshold.value();
  if (!std::isfinite(l) || l < 0.0 || l > 100000.0) {
    throw std::invalid_argument("eye distance must lie in 0..100 km before the threshold");
  }
  const double h = end.heading_deg * kDeg;
  EyePoint e;
  e.heading_deg = end.heading_deg;
  double x = 0.0, height = 0.0;  // along the landing direction from the threshold; above it
  if (l == 0.0) {
    x = kAimingPointM;
    height = kEyeHeightOnGroundM;
  } else {
    x = -l;
    height = (l + kAimingPointM) * std::tan(kGlidePathDeg * kDeg);
    e.pitch_deg = -kGlidePathDeg;
  }
  e.east_m = end.threshold_east_m + x * std::sin(h);
  e.north_m = end.threshold_north_m + x * std::cos(h);
  e.up_m = end.elevation_m + height;
  return e;
}

}  // namespace caligo
