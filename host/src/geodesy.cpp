#include "caligo/host/geodesy.hpp"

#include <GeographicLib/LocalCartesian.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace caligo::host {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

using Vec = std::array<double, 3>;
struct Axes {
  Vec forward, right, up;
};

Vec add(const Vec& a, const Vec& b, double s) {
  return {a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]};
}
Vec scaled(const Vec& a, double s) {
  return {a[0] * s, a[1] * s, a[2] * s};
}
Vec sum(const Vec& a, const Vec& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}

// The body axes of an attitude in the frame `level` (whose forward is north, right east, up up
// when the attitude is zero): heading about up (clockwise), then pitch about the new right, then
// roll about the new forward (right wing down positive) — the aerospace yaw-pitch-roll order.
Axes rotate(const Axes& level, const Attitude& a) {
  const double y = a.yaw_deg * kDeg, p = a.pitch_deg * kDeg, r = a.roll_deg * kDeg;
  // In level's own axes (forward, right, up components).
  const Vec f = {std::cos(y) * std::cos(p), std::sin(y) * std::cos(p), std::sin(p)};
  const Vec r0 = {-std::sin(y), std::cos(y), 0.0};
  const Vec u0 = {-std::cos(y) * std::sin(p), -std::sin(y) * std::sin(p), std::cos(p)};
  const Vec right = sum(scaled(r0, std::cos(r)), scaled(u0, -std::sin(r)));
  const Vec up = sum(scaled(r0, std::sin(r)), scaled(u0, std::cos(r)));
  const auto in_frame = [&](const Vec& v) {
    return sum(sum(scaled(level.forward, v[0]), scaled(level.right, v[1])), scaled(level.up, v[2]));
  };
  return {in_frame(f), in_frame(right), in_frame(up)};
}

}  // namespace

struct SceneFrame::Impl {
  GeographicLib::LocalCartesian local;
};

SceneFrame::SceneFrame(const Observer& origin) : origin_(origin) {
  if (!(std::fabs(origin.latitude_deg) <= 90.0) || !(std::fabs(origin.longitude_deg) <= 180.0) ||
      !std::isfinite(origin.elevation.value())) {
    throw std::invalid_argument("scene origin: latitude must lie in ±90, longitude in ±180");
  }
  impl_ = std::make_unique<Impl>(Impl{GeographicLib::LocalCartesian(
      origin.latitude_deg, origin.longitude_deg, origin.elevation.value())});
}

SceneFrame::~SceneFrame() = default;
SceneFrame::SceneFrame(const SceneFrame& o)
    : origin_(o.origin_), impl_(std::make_unique<Impl>(*o.impl_)) {}
SceneFrame& SceneFrame::operator=(const SceneFrame& o) {
  if (this != &o) {
    origin_ = o.origin_;
    impl_ = std::make_unique<Impl>(*o.impl_);
  }
  return *this;
}

std::array<double, 3> SceneFrame::to_scene(const GeodeticPoint& p) const {
  // The scene's up is zero at the origin's elevation (scene elevations are relative to it).
  Vec out{};
  impl_->local.Forward(p.lat_deg, p.lon_deg, p.height_m, out[0], out[1], out[2]);
  return out;
}

GeodeticPoint SceneFrame::to_geodetic(double east_m, double north_m, double up_m) const {
  GeodeticPoint p;
  impl_->local.Reverse(east_m, north_m, up_m, p.lat_deg, p.lon_deg, p.height_m);
  return p;
}

EyePoint SceneFrame::eye(const GeodeticPoint& entity, const Attitude& attitude,
                         const BodyOffset& view) const {
  Vec at{};
  std::vector<double> m(9);
  impl_->local.Forward(entity.lat_deg, entity.lon_deg, entity.height_m, at[0], at[1], at[2], m);
  // The entity's local level axes (north, east, up there) in the scene frame: v0 = M v1, M's
  // columns are the images of the entity's east, north and up.
  const Vec east = {m[0], m[3], m[6]}, north = {m[1], m[4], m[7]}, up = {m[2], m[5], m[8]};
  const Axes body = rotate({north, east, up}, attitude);
  const Axes eye_axes = rotate(body, view.rotation);
  // The offset in body axes: x forward, y right, z down.
  Vec pos = add(at, body.forward, view.x_m);
  pos = add(pos, body.right, view.y_m);
  pos = add(pos, body.up, -view.z_m);
  EyePoint e;
  e.east_m = pos[0], e.north_m = pos[1], e.up_m = pos[2];
  const Vec& f = eye_axes.forward;
  e.heading_deg = std::atan2(f[0], f[1]) / kDeg;
  if (e.heading_deg < 0.0) e.heading_deg += 360.0;
  e.pitch_deg = std::asin(std::clamp(f[2], -1.0, 1.0)) / kDeg;
  e.roll_deg = std::atan2(-eye_axes.right[2], eye_axes.up[2]) / kDeg;
  return e;
}

Attitude SceneFrame::local_attitude(const GeodeticPoint& at, const EyePoint& eye) const {
  Vec pos{};
  std::vector<double> m(9);
  impl_->local.Forward(at.lat_deg, at.lon_deg, at.height_m, pos[0], pos[1], pos[2], m);
  const Axes scene_axes = rotate({{0.0, 1.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 0.0, 1.0}},
                                 {eye.heading_deg, eye.pitch_deg, eye.roll_deg});
  // v1 = M^T v0: scene-frame vectors in the point's east, north, up.
  const auto local = [&](const Vec& v) {
    return Vec{m[0] * v[0] + m[3] * v[1] + m[6] * v[2], m[1] * v[0] + m[4] * v[1] + m[7] * v[2],
               m[2] * v[0] + m[5] * v[1] + m[8] * v[2]};
  };
  const Vec f = local(scene_axes.forward), r = local(scene_axes.right), u = local(scene_axes.up);
  Attitude a;
  a.yaw_deg = std::atan2(f[0], f[1]) / kDeg;
  if (a.yaw_deg < 0.0) a.yaw_deg += 360.0;
  a.pitch_deg = std::asin(std::clamp(f[2], -1.0, 1.0)) / kDeg;
  a.roll_deg = std::atan2(-r[2], u[2]) / kDeg;
  return a;
}

}  // namespace caligo::host
