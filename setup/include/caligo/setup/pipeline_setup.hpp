// A pipeline set up from a user's settings: the scene from any of its sources, the threshold
// model, the conditions (RVR, background or sky, light steps, instrument, fog), the eye and the
// channels — what every pipeline command (schedule, render, calligraphic, emulate, check, send,
// run, ig, qtg, demo) and every program embedding caligo starts from. One reading of each
// setting, with one meaning everywhere; errors are SettingErrors naming the option.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "caligo/core/conditions.hpp"
#include "caligo/core/scene.hpp"
#include "caligo/core/view.hpp"
#include "caligo/setup/settings.hpp"

namespace caligo::setup {

struct PipelineSetup {
  Scene scene;
  std::unique_ptr<ThresholdModel> threshold;
  Conditions conditions;  // the one carrier of the RVR set (conditions.rvr)
  EyePoint eye;
  std::vector<Channel> channels;
  ConditionInputs inputs;  // what `conditions` was resolved from (a timeline changes them)
};

// The scene a --scene setting names: "default", a TOML file (docs/scene-format.md), or an
// apt.dat airport (PATH:ICAO[:RUNWAY], or PATH:* with `within` and `of`: every airport around a
// point, docs/apt-dat.md).
Scene load_scene_setting(const std::string& scene, const std::string& within = {},
                         const std::string& of = {});
// That scene with a --light-overrides file applied (empty: as it is).
Scene load_scene_setting(const std::string& scene, const std::string& light_overrides,
                         const std::string& within, const std::string& of);

// resolve_conditions (core/conditions.hpp) with its errors as the settings that caused them.
Conditions resolve_conditions_setting(const Scene& scene, const ThresholdModel& threshold,
                                      const ConditionInputs& in);

struct ConditionSettings {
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
  SkySettings sky;
  ThresholdSettings threshold;
  LightSettings light;  // --step (and --light as an override of the instrument's edge lights)
  InstrumentSettings instrument;
  FogSettings fog;
  std::string visibility_mode = "rvr";
  double coalesce_arcmin = kDefaultCoalesceArcmin;

  // Everything read and resolved: scene, threshold, inputs, conditions, eye, side-by-side
  // channels.
  [[nodiscard]] PipelineSetup resolve() const;
  // The condition inputs these settings give, for `scene` (its circuits name the --step groups).
  [[nodiscard]] ConditionInputs inputs(const Scene& scene) const;
};

// The conditions of a setup in their documented keys (the `conditions` object of every pipeline
// command's result).
Result conditions_result(const PipelineSetup& setup);

}  // namespace caligo::setup
