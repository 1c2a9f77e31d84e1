// The scene's place on the Earth: its origin (Scene::origin, a WGS-84 point) and the local
// east-north-up frame tangent to the ellipsoid there, in which every light and surface of the
// scene lies. CIGI gives positions as WGS-84 latitude, longitude and altitude and attitudes in
// the local level frame at the entity; this converts both into the scene's frame exactly
// (GeographicLib's LocalCartesian: geodetic -> ECEF -> the origin's ENU), so a point 5 km out
// keeps the Earth's curvature (2 m of drop) and its meridian convergence (0.05 degrees at
// 47 N). Heights: the scene's elevations and CIGI's altitude are both taken as heights above the
// same datum (mean sea level); over an airport the geoid's slope is far below a centimetre.
#pragma once

#include <array>
#include <memory>

#include "caligo/core/ephemeris.hpp"
#include "caligo/core/view.hpp"

namespace caligo::geodesy {

struct GeodeticPoint {
  double lat_deg = 0.0, lon_deg = 0.0;
  double height_m = 0.0;  // above mean sea level (see the header comment)
};

// Yaw (true heading, clockwise from north), pitch (nose up) and roll (right wing down), degrees,
// in the local level frame of the point they belong to.
struct Attitude {
  double yaw_deg = 0.0, pitch_deg = 0.0, roll_deg = 0.0;
};

// The eye relative to its entity (CIGI View Control): body axes x forward, y right, z down, and
// the view's rotation relative to the body (yaw right, pitch up, roll right).
struct BodyOffset {
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;
  Attitude rotation;
};

// The geodesic between two WGS-84 points (GeographicLib's Geodesic::Inverse): its length on the
// ellipsoid and the true azimuths at each end (degrees clockwise from north, 0..360; at the
// second end the direction onward, away from the first).
struct GeodesicLine {
  double length_m = 0.0;
  double azimuth1_deg = 0.0, azimuth2_deg = 0.0;
};
[[nodiscard]] GeodesicLine geodesic_inverse(double lat1_deg, double lon1_deg, double lat2_deg,
                                            double lon2_deg);

class SceneFrame {
 public:
  // std::invalid_argument for a latitude outside ±90 or a longitude outside ±180.
  explicit SceneFrame(const Observer& origin);
  ~SceneFrame();
  SceneFrame(const SceneFrame&);
  SceneFrame& operator=(const SceneFrame&);

  // East, north, up metres in the scene frame.
  [[nodiscard]] std::array<double, 3> to_scene(const GeodeticPoint& p) const;
  [[nodiscard]] GeodeticPoint to_geodetic(double east_m, double north_m, double up_m) const;
  // The eye of an entity at `entity` with attitude `attitude`, offset by `view`: its position
  // and its heading, pitch and roll, all in the scene frame (core/view.hpp's EyePoint).
  [[nodiscard]] EyePoint eye(const GeodeticPoint& entity, const Attitude& attitude,
                             const BodyOffset& view = {}) const;
  // The other way: the attitude, in the local level frame at `at`, of a view whose heading,
  // pitch and roll in the scene frame are `eye`'s (what a host sends for an eye it placed).
  [[nodiscard]] Attitude local_attitude(const GeodeticPoint& at, const EyePoint& eye) const;
  [[nodiscard]] const Observer& origin() const { return origin_; }

 private:
  struct Impl;
  Observer origin_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace caligo::geodesy
