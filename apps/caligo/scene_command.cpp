// `caligo scene info`: where a scene is (its WGS-84 origin), its runways (their geodesic lengths
// and true headings) and where their ends are, in the scene's east-north-up frame and as latitude
// and longitude (host/geodesy.hpp), and its lights by kind. `caligo scene import`: an apt.dat
// airport written as a scene file.
#include "scene_command.hpp"

#include <array>
#include <cmath>
#include <fstream>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "caligo/airports/airport_scene.hpp"
#include "caligo/core/scene.hpp"
#include "caligo/geodesy/geodesy.hpp"
#include "cli_support.hpp"
#include "condition_args.hpp"

namespace caligo::cli {

void add_scene_command(CLI::App& app) {
  struct Args {
    SceneArgs scene;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  auto* scene_cmd =
      app.add_subcommand("scene", "what a scene holds; an apt.dat airport as a scene file");
  scene_cmd->require_subcommand(1);
  auto* info = scene_cmd->add_subcommand(
      "info",
      "the scene's geodetic origin, its runways (geodesic length, true heading) and each end's "
      "position (scene frame and WGS-84), its lights by kind and its circuits");
  args->scene.add(*info);
  info->add_flag("--json", args->json, "print as JSON");
  info->callback([args] {
    const Scene scene = args->scene.load();
    const geodesy::SceneFrame frame(scene.origin);
    Json out;
    out["scene"] = scene.name;
    out["origin"] = {{"lat", scene.origin.latitude_deg},
                     {"lon", scene.origin.longitude_deg},
                     {"elevation_m", scene.origin.elevation.value()}};
    // Runway ends come in pairs, a runway's first end then its reciprocal (core/scene.hpp).
    Json runways = Json::array();
    for (std::size_t k = 0; k < scene.runway_ends.size(); k += 2) {
      Json designators = Json::array(), ends = Json::array();
      // The runway's physical ends (a displaced threshold's distance behind each threshold).
      std::vector<geodesy::GeodeticPoint> physical;
      for (std::size_t j = k; j < k + 2 && j < scene.runway_ends.size(); ++j) {
        const RunwayEnd& e = scene.runway_ends[j];
        const double h = e.heading_deg * kDeg;
        physical.push_back(frame.to_geodetic(
            e.threshold_east_m - e.displaced_threshold_m * std::sin(h),
            e.threshold_north_m - e.displaced_threshold_m * std::cos(h), e.elevation_m));
        const geodesy::GeodeticPoint g =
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
      Json runway = {{"designators", designators}};
      if (physical.size() == 2) {
        // On the ellipsoid, end to end (GeographicLib's geodesic): the true heading is the
        // azimuth at the first end toward the second.
        const geodesy::GeodesicLine g = geodesy::geodesic_inverse(
            physical[0].lat_deg, physical[0].lon_deg, physical[1].lat_deg, physical[1].lon_deg);
        runway["length_m"] = g.length_m;
        runway["true_heading_deg"] = g.azimuth1_deg;
        runway["width_m"] = scene.runway_ends[k].width.value();
      }
      runway["ends"] = ends;
      runways.push_back(runway);
    }
    out["runways"] = runways;
    out["lights"] = scene.lights.size();
    std::array<std::size_t, kLightKindCount> per_kind{};
    for (const LightPoint& l : scene.lights) ++per_kind[static_cast<std::size_t>(l.kind)];
    Json kinds = Json::object();
    for (int i = 0; i < kLightKindCount; ++i) {
      kinds[std::string(to_string(static_cast<LightKind>(i)))] =
          per_kind[static_cast<std::size_t>(i)];
    }
    out["lights_per_kind"] = kinds;
    out["definitions"] = scene.definitions.size();
    out["circuits"] = scene.step_groups;
    print_result(out, args->json);
  });

  struct ImportArgs {
    std::string file, airport, runway, out;
    bool json = false;
  };
  auto imp = std::make_shared<ImportArgs>();
  auto* import = scene_cmd->add_subcommand(
      "import",
      "one airport of an X-Plane apt.dat (.dat or .dat.gz) written as a scene file: its origin, "
      "every light definition, light and runway end listed (docs/apt-dat.md)");
  import->add_option("file", imp->file, "the apt.dat (plain or gzip)")->required();
  import->add_option("--airport", imp->airport, "the airport's ICAO code")->required();
  import->add_option("--runway", imp->runway,
                     "the in-use runway end, listed first (default: the file's first)");
  import->add_option("--out", imp->out, "the scene file to write (TOML)")->required();
  import->add_flag("--json", imp->json, "print the summary as JSON");
  import->callback([imp] {
    const std::string name =
        imp->file + ":" + imp->airport + (imp->runway.empty() ? "" : ":" + imp->runway);
  if (!airports::parse_apt_scene_name(name)) {
    throw UsageError("file '" + imp->file + "': an apt.dat's name ends .dat or .dat.gz");
  }
  const Scene scene = setup::load_scene_setting(name);
  const std::string text = write_scene_toml(scene);
  std::ofstream file(imp->out, std::ios::binary);
  file << text;
  file.close();
  if (!file) throw UsageError("--out '" + imp->out + "': cannot write");
  Json out;
  out["scene"] = scene.name;
  out["out"] = imp->out;
  out["bytes"] = text.size();
  out["lights"] = scene.lights.size();
  out["definitions"] = scene.definitions.size();
  out["runway_ends"] = scene.runway_ends.size();
  print_result(out, imp->json);
});
}  // namespace caligo::cli

}  // namespace caligo::cli
