// The condition options every pipeline command shares (schedule, and the render, calligraphic,
// emulate, check and send commands that follow it), with one meaning everywhere:
// --scene, --rvr, --time with --lat/--lon/--sky, --background, --step, the threshold model,
// the instrument options, the runway, the eye and the channels.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "caligo/setup/pipeline_setup.hpp"
#include "cli_support.hpp"
#include "instrument_args.hpp"
#include "sky_args.hpp"

namespace caligo::cli {

using setup::PipelineSetup;

// Fog with height (docs/rvr-model.md, "Fog with height"): --fog-top switches it on.
void add_fog_options(CLI::App& cmd, setup::FogSettings& s);

// --scene, and --within/--of for an apt.dat's every airport around a point (`PATH:*`).
struct SceneArgs {
  std::string scene = "default";
  std::string within, of;
  void add(CLI::App& cmd, const std::string& help = "");
  [[nodiscard]] Scene load() const { return setup::load_scene_setting(scene, within, of); }
};

// The pipeline's settings (setup/pipeline_setup.hpp: resolve(), inputs()) as options.
struct ConditionArgs : setup::ConditionSettings {
  void add(CLI::App& cmd);
};

// Adds --scene, --within and --of to a command.
void add_scene_options(CLI::App& cmd, std::string& scene, std::string& within, std::string& of,
                       const std::string& help);
// The --scene option's help (every form it takes).
inline constexpr const char* kSceneHelp =
    "scene: a file (TOML, docs/scene-format.md), 'default', or an airport of an X-Plane apt.dat "
    "(.dat or .dat.gz): PATH:ICAO[:RUNWAY], or PATH:* with --within and --of (docs/apt-dat.md)";

// The conditions of a setup as JSON (`conditions` object of every pipeline command).
inline Json conditions_json(const PipelineSetup& setup) {
  return setup::conditions_result(setup);
}

}  // namespace caligo::cli
