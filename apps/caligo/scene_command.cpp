// `caligo scene info`: where a scene is (its WGS-84 origin) and where its runway ends are, in the
// scene's east-north-up frame and as latitude and longitude (host/geodesy.hpp).
#include "scene_command.hpp"

#include <memory>
#include <string>

#include "caligo/core/scene.hpp"
#include "caligo/host/geodesy.hpp"
#include "cli_support.hpp"
#include "condition_args.hpp"

namespace caligo::cli {

void add_scene_command(CLI::App& app) {
  struct Args {
    std::string scene = "default";
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  auto* scene_cmd = app.add_subcommand("scene", "what a scene file holds");
  scene_cmd->require_subcommand(1);
  auto* info = scene_cmd->add_subcommand(
      "info",
      "the scene's geodetic origin, its runways and each end's position (scene frame "
      "and WGS-84), its lights and circuits");
  info->add_option("--scene", args->scene, "scene file (TOML, docs/scene-format.md) or 'default'")
      ->capture_default_str();
  info->add_flag("--json", args->json, "print as JSON");
  info->callback([args] {
    const Scene scene = scene_from_option(args->scene);
    const host::SceneFrame frame(scene.origin);
    Json out;
    out["scene"] = scene.name;
    out["origin"] = {{"lat", scene.origin.latitude_deg},
                     {"lon", scene.origin.longitude_deg},
                     {"elevation_m", scene.origin.elevation.value()}};
    // Runway ends come in pairs, a runway's first end then its reciprocal (core/scene.hpp).
    Json runways = Json::array();
    for (std::size_t k = 0; k < scene.runway_ends.size(); k += 2) {
      Json designators = Json::array(), ends = Json::array();
      for (std::size_t j = k; j < k + 2 && j < scene.runway_ends.size(); ++j) {
        const RunwayEnd& e = scene.runway_ends[j];
        const host::GeodeticPoint g =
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
                        {"width_m", e.width.value()}});
      }
      runways.push_back({{"designators", designators}, {"ends", ends}});
    }
    out["runways"] = runways;
    out["lights"] = scene.lights.size();
    out["definitions"] = scene.definitions.size();
    out["circuits"] = scene.step_groups;
    print_result(out, args->json);
  });
}

}  // namespace caligo::cli
