#include "caligo/geodesy/geodesy.hpp"

#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace caligo::geodesy {
namespace {

using Vec = glm::dvec3;
struct Axes {
  Vec forward, right, up;
};

// The body axes of an attitude in the frame `level` (whose forward is north, right east, up up
// when the attitude is zero): heading about up (clockwise), then pitch about the new right, then
// roll about the new forward (right wing down positive) — the aerospace yaw-pitch-roll order.
Axes rotate(const Axes& level, const Attitude& a) {
  const double y = a.yaw_deg * kDeg, p = a.pitch_deg * kDeg, r = a.roll_deg * kDeg;
  // In level's own axes (forward, right, up components).
  const Vec f{std::cos(y) * std::cos(p), std::sin(y) * std::cos(p), std::sin(p)};
  const Vec r0{-std::sin(y), std::cos(y), 0.0};
  const Vec u0{-std::cos(y) * std::sin(p), -std::sin(y) * std::sin(p), std::cos(p)};
  const Vec right = r0 * std::cos(r) + u0 * -std::sin(r);
  const Vec up = r0 * std::sin(r) + u0 * std::cos(r);
  // v's components along level's axes, as a vector of the frame level is given in.
  const glm::dmat3 in_frame(level.forward, level.right, level.up);
  return {in_frame * f, in_frame * right, in_frame * up};
}

}  // namespace

GeodesicLine geodesic_inverse(double lat1_deg, double lon1_deg, double lat2_deg, double lon2_deg) {
  GeodesicLine g;
  GeographicLib::Geodesic::WGS84().Inverse(lat1_deg, lon1_deg, lat2_deg, lon2_deg, g.length_m,
                                           g.azimuth1_deg, g.azimuth2_deg);
  const auto wrap = [](double a) { return a < 0.0 ? a + 360.0 : a; };
  g.azimuth1_deg = wrap(g.azimuth1_deg), g.azimuth2_deg = wrap(g.azimuth2_deg);
  return g;
}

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
  std::array<double, 3> out{};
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
  impl_->local.Forward(entity.lat_deg, entity.lon_deg, entity.height_m, at.x, at.y, at.z, m);
  // The entity's local level axes (north, east, up there) in the scene frame: v0 = M v1 with M
  // row-major in m, so M's columns are the images of the entity's east, north and up.
  const Vec east{m[0], m[3], m[6]}, north{m[1], m[4], m[7]}, up{m[2], m[5], m[8]};
  const Axes body = rotate({north, east, up}, attitude);
  const Axes eye_axes = rotate(body, view.rotation);
  // The offset in body axes: x forward, y right, z down.
  const Vec pos = at + body.forward * view.x_m + body.right * view.y_m + body.up * -view.z_m;
  EyePoint e;
  e.east_m = pos[0], e.north_m = pos[1], e.up_m = pos[2];
  const Vec& f = eye_axes.forward;
  e.heading_deg = std::atan2(f.x, f.y) / kDeg;
  if (e.heading_deg < 0.0) e.heading_deg += 360.0;
  e.pitch_deg = std::asin(std::clamp(f[2], -1.0, 1.0)) / kDeg;
  e.roll_deg = std::atan2(-eye_axes.right[2], eye_axes.up[2]) / kDeg;
  return e;
}

Attitude SceneFrame::local_attitude(const GeodeticPoint& at, const EyePoint& eye) const {
  Vec pos{};
  std::vector<double> m(9);
  impl_->local.Forward(at.lat_deg, at.lon_deg, at.height_m, pos.x, pos.y, pos.z, m);
  const Axes scene_axes = rotate({{0.0, 1.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 0.0, 1.0}},
                                 {eye.heading_deg, eye.pitch_deg, eye.roll_deg});
  // v1 = M^T v0: scene-frame vectors in the point's east, north, up. m holds M row-major, which
  // read column-major (GLM's order) is M^T.
  const glm::dmat3 local = glm::make_mat3(m.data());
  const Vec f = local * scene_axes.forward, r = local * scene_axes.right, u = local * scene_axes.up;
  Attitude a;
  a.yaw_deg = std::atan2(f[0], f[1]) / kDeg;
  if (a.yaw_deg < 0.0) a.yaw_deg += 360.0;
  a.pitch_deg = std::asin(std::clamp(f[2], -1.0, 1.0)) / kDeg;
  a.roll_deg = std::atan2(-r[2], u[2]) / kDeg;
  return a;
}

}  // namespace caligo::geodesy
