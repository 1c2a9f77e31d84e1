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

#include "caligo/core/conditions.hpp"
#include "caligo/core/scene.hpp"
#include "caligo/core/view.hpp"
#include "cli_support.hpp"
#include "instrument_args.hpp"
#include "sky_args.hpp"

namespace caligo::cli {

struct PipelineSetup {
  Scene scene;
  std::unique_ptr<ThresholdModel> threshold;
  Conditions conditions;
  EyePoint eye;
  std::vector<Channel> channels;
  ConditionInputs inputs;  // what `conditions` was resolved from (a timeline changes them)
};

// Fog with height (docs/rvr-model.md, "Fog with height"): --fog-top switches it on.
struct FogArgs {
  std::string top;  // the layer's top (empty: one sigma everywhere)
  std::string transition = "exponential";
  std::string transition_depth = "10m";  // T (linear) or H (exponential)
  std::string air_visibility = "10km";   // the MOR of the air above
  std::string instrument_height = "2.5m";
  void add(CLI::App& cmd);
  // The shape (fog_sigma unset) when --fog-top is given.
  [[nodiscard]] std::optional<FogProfile> shape() const;
};

// --scene, and --within/--of for an apt.dat's every airport around a point (`PATH:*`).
struct SceneArgs {
  std::string scene = "default";
  std::string within, of;
  void add(CLI::App& cmd, const std::string& help = "");
  [[nodiscard]] Scene load() const;  // errors become UsageError
};

struct ConditionArgs {
  std::string scene = "default";
  std::string scene_within, scene_of;
  std::string light_overrides;  // a light-overrides TOML applied to the scene
  std::string rvr = "1200ft";
  std::string background;
  std::string runway;
  std::string eye_distance;
  std::string eye;  // x,y,z in metres (east, north, up)
  std::string heading, pitch = "0";
  int channels = 3;
  SkyArgs sky;
  ThresholdArgs threshold;
  LightArgs light;  // --step (and --light as an override of the instrument's edge lights)
  InstrumentArgs instrument;
  FogArgs fog;
  std::string visibility_mode = "rvr";
  double coalesce_arcmin = kDefaultCoalesceArcmin;

  void add(CLI::App& cmd);
  [[nodiscard]] PipelineSetup resolve() const;
  [[nodiscard]] ConditionInputs inputs(const Scene& loaded) const;
};

// The scene a --scene option names: a TOML file, "default", or an apt.dat's airport
// (PATH:ICAO[:RUNWAY], or PATH:* with `within` and `of`); errors become UsageError.
Scene scene_from_option(const std::string& option_value, const std::string& within = {},
                        const std::string& of = {});
// That scene with a --light-overrides file applied (none: as it is); errors become UsageError.
Scene scene_from_options(const std::string& scene_option, const std::string& overrides_option,
                         const std::string& within = {}, const std::string& of = {});
// Adds --scene, --within and --of to a command.
void add_scene_options(CLI::App& cmd, std::string& scene, std::string& within, std::string& of,
                       const std::string& help);
// The --scene option's help (every form it takes).
inline constexpr const char* kSceneHelp =
    "scene: a file (TOML, docs/scene-format.md), 'default', or an airport of an X-Plane apt.dat "
    "(.dat or .dat.gz): PATH:ICAO[:RUNWAY], or PATH:* with --within and --of (docs/apt-dat.md)";

// resolve_conditions with its errors as the options that caused them.
Conditions resolve_or_usage(const Scene& scene, const ThresholdModel& threshold,
                            const ConditionInputs& in);

// The conditions of a setup as JSON (`conditions` object of every pipeline command).
Json conditions_json(const PipelineSetup& setup);

}  // namespace caligo::cli
