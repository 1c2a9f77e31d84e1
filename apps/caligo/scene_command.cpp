// `caligo scene info`: where a scene is (its WGS-84 origin), its runways (their geodesic lengths
// and true headings) and where their ends are, in the scene's east-north-up frame and as latitude
// and longitude (host/geodesy.hpp), and its lights by kind. `caligo scene import`: an apt.dat
// airport written as a scene file.

#include "commands.hpp"
#include "options.hpp"

#include <memory>
#include <string>

#include "caligo/airports/airport_scene.hpp"
#include "caligo/core/scene.hpp"
#include "caligo/geodesy/scene_info.hpp"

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
    const Json out = geodesy::scene_info_result(args->scene.load());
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
  write_text(imp->out, text, "--out");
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
