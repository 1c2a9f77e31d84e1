#include "caligo/geodesy/scene_info.hpp"

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "caligo/geodesy/geodesy.hpp"

namespace caligo::geodesy {
namespace {

// A runway (its ends k and k+1): designators, ends, and on the ellipsoid end to end.
Result runway_result(const Scene& scene, const SceneFrame& frame, std::size_t k) {
  Result designators = Result::array(), ends = Result::array();
  // The runway's physical ends (a displaced threshold's distance behind each threshold).
  std::vector<GeodeticPoint> physical;
  for (std::size_t j = k; j < k + 2 && j < scene.runway_ends.size(); ++j) {
    const RunwayEnd& e = scene.runway_ends[j];
    const double h = e.heading_deg * kDeg;
    physical.push_back(frame.to_geodetic(
        e.threshold_east_m - e.displaced_threshold_m * std::sin(h),
        e.threshold_north_m - e.displaced_threshold_m * std::cos(h), e.elevation_m));
    const GeodeticPoint g =
        frame.to_geodetic(e.threshold_east_m, e.threshold_north_m, e.elevation_m);
    designators.push_back(e.designator);
    ends.push_back({{"designator", e.designator},
                    {"east_m", e.threshold_east_m},
                    {"north_m", e.threshold_north_m},
                    {"elevation_m", g.height_m},
                    {"lat", g.lat_deg},
                    {"lon", g.lon_deg},
                    {"heading_deg", e.heading_deg},
                    {"length_m", e.length.value()},
                    {"width_m", e.width.value()},
                    {"displaced_threshold_m", e.displaced_threshold_m}});
  }
  Result runway = {{"designators", designators}};
  if (physical.size() == 2) {
    // GeographicLib's geodesic: the true heading is the azimuth at the first end toward the
    // second.
    const GeodesicLine g = geodesic_inverse(physical[0].lat_deg, physical[0].lon_deg,
                                            physical[1].lat_deg, physical[1].lon_deg);
    runway["length_m"] = g.length_m;
    runway["true_heading_deg"] = g.azimuth1_deg;
    runway["width_m"] = scene.runway_ends[k].width.value();
  }
  runway["ends"] = ends;
  return runway;
}

}  // namespace

Result scene_info_result(const Scene& scene) {
  const SceneFrame frame(scene.origin);
  Result out;
  out["scene"] = scene.name;
  out["origin"] = {{"lat", scene.origin.latitude_deg},
                   {"lon", scene.origin.longitude_deg},
                   {"elevation_m", scene.origin.elevation.value()}};
  // Runway ends come in pairs, a runway's first end then its reciprocal (core/scene.hpp).
  Result runways = Result::array();
  for (std::size_t k = 0; k < scene.runway_ends.size(); k += 2) {
    runways.push_back(runway_result(scene, frame, k));
  }
  out["runways"] = runways;
  out["lights"] = scene.lights.size();
  std::array<std::size_t, kLightKindCount> per_kind{};
  for (const LightPoint& l : scene.lights) ++per_kind[static_cast<std::size_t>(l.kind)];
  Result kinds = Result::object();
  for (int i = 0; i < kLightKindCount; ++i) {
    kinds[std::string(to_string(static_cast<LightKind>(i)))] =
        per_kind[static_cast<std::size_t>(i)];
  }
  out["lights_per_kind"] = kinds;
  out["definitions"] = scene.definitions.size();
  out["circuits"] = scene.step_groups;
  return out;
}

}  // namespace caligo::geodesy
