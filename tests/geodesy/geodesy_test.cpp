// The scene's WGS-84 frame against closed forms: the ellipsoid's radii of curvature for small
// offsets, the Earth's curvature drop, meridian convergence, and the eye's axes against
// core/view.hpp's own basis.
#include "caligo/geodesy/geodesy.hpp"
#include "caligo/geodesy/scene_info.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "caligo/core/scene.hpp"

namespace caligo::geodesy {
namespace {

// WGS-84: a = 6 378 137 m, f = 1 / 298.257223563.
constexpr double kA = 6378137.0;
constexpr double kF = 1.0 / 298.257223563;
const double kE2 = kF * (2.0 - kF);

double meridional_radius(double lat_deg) {
  const double s = std::sin(lat_deg * kDeg);
  return kA * (1.0 - kE2) / std::pow(1.0 - kE2 * s * s, 1.5);
}
double normal_radius(double lat_deg) {
  const double s = std::sin(lat_deg * kDeg);
  return kA / std::sqrt(1.0 - kE2 * s * s);
}

TEST(SceneFrame, SmallOffsetsMatchTheEllipsoidsRadiiOfCurvature) {
  const Observer origin{47.45, 8.56, Metres(430.0)};
  const SceneFrame frame(origin);
  const auto o = frame.to_scene({47.45, 8.56, 430.0});
  EXPECT_NEAR(o[0], 0.0, 1e-6);
  EXPECT_NEAR(o[1], 0.0, 1e-6);
  EXPECT_NEAR(o[2], 0.0, 1e-6);
  // 0.001 degrees of latitude north: M dphi metres north (to a few mm over 111 m).
  const auto n = frame.to_scene({47.451, 8.56, 430.0});
  EXPECT_NEAR(n[1], meridional_radius(47.4505) * 0.001 * kDeg, 0.01);
  EXPECT_NEAR(n[0], 0.0, 1e-6);
  // 0.001 degrees of longitude east: N cos(phi) dlambda.
  const auto e = frame.to_scene({47.45, 8.561, 430.0});
  EXPECT_NEAR(e[0], normal_radius(47.45) * std::cos(47.45 * kDeg) * 0.001 * kDeg, 0.01);
  // 5 km north at the same height: the tangent plane rises above the ellipsoid by about
  // d^2 / 2R, so the point is that far below the scene's up = 0.
  const double dlat = 5000.0 / meridional_radius(47.45) / kDeg;
  const auto far = frame.to_scene({47.45 + dlat, 8.56, 430.0});
  const double r = std::sqrt(meridional_radius(47.45) * normal_radius(47.45));
  EXPECT_NEAR(far[2], -far[1] * far[1] / (2.0 * r), 0.05);
  EXPECT_NEAR(far[2], -1.96, 0.05);
  // And back.
  const GeodeticPoint back = frame.to_geodetic(far[0], far[1], far[2]);
  EXPECT_NEAR(back.lat_deg, 47.45 + dlat, 1e-10);
  EXPECT_NEAR(back.lon_deg, 8.56, 1e-10);
  EXPECT_NEAR(back.height_m, 430.0, 1e-6);
}

TEST(SceneFrame, AnEntityAtTheOriginHasTheScenesAxes) {
  const SceneFrame frame(Observer{47.45, 8.56, Metres(430.0)});
  const EyePoint eye = frame.eye({47.45, 8.56, 480.0}, {280.0, -3.0, 10.0});
  EXPECT_NEAR(eye.up_m, 50.0, 1e-6);
  EXPECT_NEAR(eye.heading_deg, 280.0, 1e-9);
  EXPECT_NEAR(eye.pitch_deg, -3.0, 1e-9);
  EXPECT_NEAR(eye.roll_deg, 10.0, 1e-9);
}

TEST(SceneFrame, TheViewOffsetIsInBodyAxesAndItsRotationRelativeToTheBody) {
  const SceneFrame frame(Observer{0.0, 0.0, Metres(0.0)});
  // Heading east, level: body forward = east, right = south, down = down.
  BodyOffset view;
  view.x_m = 10.0, view.y_m = 2.0, view.z_m = -1.5;  // 10 m ahead, 2 m right, 1.5 m up
  view.rotation.yaw_deg = 30.0;
  view.rotation.pitch_deg = -5.0;
  const EyePoint eye = frame.eye({0.0, 0.0, 100.0}, {90.0, 0.0, 0.0}, view);
  EXPECT_NEAR(eye.east_m, 10.0, 1e-6);
  EXPECT_NEAR(eye.north_m, -2.0, 1e-6);
  EXPECT_NEAR(eye.up_m, 101.5, 1e-6);
  EXPECT_NEAR(eye.heading_deg, 120.0, 1e-9);
  EXPECT_NEAR(eye.pitch_deg, -5.0, 1e-9);
  EXPECT_NEAR(eye.roll_deg, 0.0, 1e-9);
  // Pitched up 10 and rolled 20 right: the eye's basis is core/view.hpp's for those angles.
  const EyePoint tilted = frame.eye({0.0, 0.0, 100.0}, {45.0, 10.0, 20.0});
  const ViewBasis b = eye_basis(tilted);
  const double h = 45.0 * kDeg, p = 10.0 * kDeg, rr = 20.0 * kDeg;
  EXPECT_NEAR(b.forward[0], std::sin(h) * std::cos(p), 1e-9);
  EXPECT_NEAR(b.forward[2], std::sin(p), 1e-9);
  EXPECT_NEAR(b.right[2], -std::sin(rr) * std::cos(p), 1e-9);  // right wing down
}

TEST(SceneFrame, HeadingsFarFromTheOriginTurnByTheMeridianConvergence) {
  // 10 km east of the origin at 47.45 N, true north there is turned from the scene's north by
  // about dlambda sin(phi) (the convergence of the meridians): a true heading of 0 reads as
  // -0.0977 degrees in the scene frame (0.1326 degrees of longitude times sin 47.45).
  const SceneFrame frame(Observer{47.45, 8.56, Metres(430.0)});
  const double dlon = 10000.0 / (normal_radius(47.45) * std::cos(47.45 * kDeg)) / kDeg;
  const EyePoint eye = frame.eye({47.45, 8.56 + dlon, 430.0}, {0.0, 0.0, 0.0});
  const double convergence = dlon * std::sin(47.45 * kDeg);
  EXPECT_NEAR(eye.heading_deg, 360.0 - convergence, 2e-4);
  EXPECT_NEAR(convergence, 0.0977, 1e-4);
}

TEST(SceneFrame, ALocalAttitudeGivesTheSceneEyeBack) {
  const SceneFrame frame(Observer{47.45, 8.56, Metres(430.0)});
  EyePoint want;
  want.east_m = 4000.0, want.north_m = -3000.0, want.up_m = 260.0;
  want.heading_deg = 281.5, want.pitch_deg = -3.0, want.roll_deg = 2.0;
  const GeodeticPoint at = frame.to_geodetic(want.east_m, want.north_m, want.up_m);
  const Attitude a = frame.local_attitude(at, want);
  // True heading differs from the scene's by the convergence (nonzero this far out).
  EXPECT_GT(std::fabs(a.yaw_deg - want.heading_deg), 0.01);
  const EyePoint got = frame.eye(at, a);
  EXPECT_NEAR(got.east_m, want.east_m, 1e-6);
  EXPECT_NEAR(got.north_m, want.north_m, 1e-6);
  EXPECT_NEAR(got.up_m, want.up_m, 1e-6);
  EXPECT_NEAR(got.heading_deg, want.heading_deg, 1e-9);
  EXPECT_NEAR(got.pitch_deg, want.pitch_deg, 1e-9);
  EXPECT_NEAR(got.roll_deg, want.roll_deg, 1e-9);
}

TEST(SceneFrame, RefusesAnOriginOffTheEarth) {
  EXPECT_THROW(SceneFrame(Observer{91.0, 0.0, Metres(0.0)}), std::invalid_argument);
  EXPECT_THROW(SceneFrame(Observer{0.0, 181.0, Metres(0.0)}), std::invalid_argument);
}

TEST(SceneFrame, TheDefaultSceneHasAnOrigin) {
  const Scene s = default_scene();
  EXPECT_DOUBLE_EQ(s.origin.latitude_deg, 47.45);
  EXPECT_DOUBLE_EQ(s.origin.longitude_deg, 8.56);
  EXPECT_DOUBLE_EQ(s.origin.elevation.value(), 430.0);
}

// `scene info`: each runway from physical end to physical end on the ellipsoid — for the default
// scene's runway (no displaced threshold) its length and the reciprocal ends' headings.
TEST(SceneInfo, ARunwaysGeodesicLengthAndHeadingAreItsEnds) {
  const Scene scene = default_scene();
  const Result r = scene_info_result(scene);
  ASSERT_EQ(r["runways"].size(), scene.runway_ends.size() / 2);
  const RunwayEnd& e = scene.runway_ends[0];
  const Result& runway = r["runways"][0];
  EXPECT_EQ(runway["designators"][0], e.designator);
  // The ends lie at the field's elevation h, the geodesic on the ellipsoid: shorter by R/(R+h)
  // (R the earth's mean radius). The scene frame's north is the origin's meridian, so the true
  // heading at an end is the grid heading plus the meridians' convergence (λ − λ0)·sin φ.
  const double h = r["runways"][0]["ends"][0]["elevation_m"].get<double>();
  EXPECT_NEAR(runway["length_m"].get<double>(), e.length.value() * 6371000.0 / (6371000.0 + h),
              0.01);
  const double lat = runway["ends"][0]["lat"].get<double>(), lon = runway["ends"][0]["lon"];
  const double convergence = (lon - scene.origin.longitude_deg) * std::sin(lat * kDeg);
  EXPECT_NEAR(runway["true_heading_deg"].get<double>(), e.heading_deg + convergence, 1e-4);
  EXPECT_EQ(r["lights"], scene.lights.size());
  std::size_t per_kind = 0;
  for (const auto& [kind, n] : r["lights_per_kind"].items()) per_kind += n.get<std::size_t>();
  EXPECT_EQ(per_kind, scene.lights.size());
}

}  // namespace
}  // namespace caligo::geodesy
