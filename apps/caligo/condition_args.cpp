#include "condition_args.hpp"

#include "caligo/airports/airport_scene.hpp"
#include "caligo/core/light_overrides.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace caligo::cli {

void ConditionArgs::add(CLI::App& cmd) {
  add_scene_options(cmd, scene, scene_within, scene_of, kSceneHelp);
  cmd.add_option("--light-overrides", light_overrides,
                 "light properties refined over the scene's, by kind and by light id (TOML, "
                 "docs/light-overrides.md; `caligo view` saves them)");
  cmd.add_option("--rvr", rvr, "runway visual range set by the instructor (m, ft)")
      ->capture_default_str();
  cmd.add_option("--background", background,
                 "background luminance B (cd/m2, nt, fL); overrides the sky model's "
                 "(default without --time: night, 1e-3 cd/m2)");
  cmd.add_option("--runway", runway, "landing end for the instrument and the eye (default: first)");
  cmd.add_option("--eye-distance", eye_distance,
                 "eye on a 3 deg glide path this far before the threshold (m, ft); 0: on the "
                 "runway at the aiming point, 5 m up (default)");
  cmd.add_option("--eye", eye, "eye position east,north,up in metres (with --heading, --pitch)");
  cmd.add_option("--heading", heading, "eye heading, degrees east of north (with --eye)");
  cmd.add_option("--pitch", pitch, "eye pitch, degrees up (with --eye)")->capture_default_str();
  cmd.add_option("--channels", channels,
                 "display channels side by side, 60 deg each (3: a 180 deg view)")
      ->capture_default_str()
      ->check(CLI::Range(1, 16));
  sky.add(cmd);
  threshold.add(cmd, "--threshold", false);
  light.add(cmd, false, "", true);
  instrument.add(cmd);
  fog.add(cmd);
  cmd.add_option("--visibility-mode", visibility_mode,
                 "rvr: the setting is the RVR instrument's, each light alone; flight: what a pilot "
                 "in flight sees, lights within --coalesce-arcmin of each other one point source "
                 "(docs/rvr-model.md, Flight visibility)")
      ->capture_default_str()
      ->check(CLI::IsMember({"rvr", "flight"}));
  cmd.add_option("--coalesce-arcmin", coalesce_arcmin,
                 "flight visibility: the resolution element within which lights coalesce")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 60.0));
}

void FogArgs::add(CLI::App& cmd) {
  cmd.add_option("--fog-top", top,
                 "fog with height: a ground-fog layer this deep (m, ft), the RVR fixing its "
                 "extinction at the instrument; clearer air above (default: one extinction "
                 "everywhere)");
  cmd.add_option("--fog-transition", transition,
                 "with --fog-top: how the layer thins above its top, linear or exponential")
      ->capture_default_str()
      ->check(CLI::IsMember({"linear", "exponential"}));
  cmd.add_option("--fog-transition-depth", transition_depth,
                 "with --fog-top: the transition's depth (linear) or scale height (exponential)")
      ->capture_default_str();
  cmd.add_option("--fog-air-visibility", air_visibility,
                 "with --fog-top: the meteorological optical range of the air above the layer")
      ->capture_default_str();
  cmd.add_option("--instrument-height", instrument_height,
                 "with --fog-top: the RVR instrument's height above the runway")
      ->capture_default_str();
}

std::optional<FogProfile> FogArgs::shape() const {
  if (top.empty()) return std::nullopt;
  FogProfile f;
  f.top = parse_option("--fog-top", top, parse_length);
  f.transition = transition == "linear" ? FogTransition::linear : FogTransition::exponential;
  f.transition_m = parse_option("--fog-transition-depth", transition_depth, parse_length);
  f.air_sigma =
      extinction_from_mor(parse_option("--fog-air-visibility", air_visibility, parse_length));
  return f;
}

namespace {

std::vector<double> parse_triple(const std::string& option, const std::string& text) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    try {
      std::size_t used = 0;
      const double x = std::stod(part, &used);
      if (used != part.size() || !std::isfinite(x)) throw std::invalid_argument(part);
      v.push_back(x);
    } catch (const std::exception&) {
      throw UsageError(option + ": '" + text + "' is not x,y,z in metres (three numbers)");
    }
  }
  if (v.size() != 3) throw UsageError(option + ": '" + text + "' is not x,y,z (three numbers)");
  return v;
}

}  // namespace

ConditionInputs ConditionArgs::inputs(const Scene& loaded) const {
  ConditionInputs in;
  in.rvr = parse_option("--rvr", rvr, parse_length);
  if (!background.empty())
    in.background = parse_option("--background", background, parse_luminance);
  if (!sky.time.empty()) {
    in.time = sky.parse_time("--time", sky.time);
    if (!sky.lat.empty() || !sky.lon.empty()) {
      sky.require_complete(false);
      in.observer = sky.observer();
    }
    in.sky = sky.options();
  } else if (!sky.lat.empty() || !sky.lon.empty()) {
    throw UsageError("--lat/--lon: give --time too (the sky needs a time)");
  }
  // Without a sky too: the model gives the illuminance that lights the surfaces under a fixed
  // --background (with one, sky.options() has it already).
  if (sky.time.empty()) {
    in.sky.background_model =
        parse_option("--background-model", sky.background_model, parse_background_model);
  }
  try {
    in.light_steps = parse_circuit_steps(light.circuit_steps, loaded.step_groups);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--step: ") + e.what());
  }
  in.instrument = instrument.options();
  in.runway = runway;
  in.fog = fog.shape();
  in.visibility_mode = parse_visibility_mode(visibility_mode);
  in.coalesce_arcmin = coalesce_arcmin;
  if (in.fog) {
    in.instrument_height = parse_option("--instrument-height", fog.instrument_height, parse_length);
  }
  if (!light.light.empty())
    in.instrument_light = parse_option("--light", light.light, parse_intensity);
  return in;
}

Conditions resolve_or_usage(const Scene& scene, const ThresholdModel& threshold,
                            const ConditionInputs& in) {
  try {
    return resolve_conditions(scene, threshold, in);
  } catch (const std::domain_error& e) {
    throw UsageError(std::string("--rvr: ") + e.what());
  } catch (const FogError& e) {
    throw UsageError(std::string("--fog-top: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--runway: ") + e.what());
  }
}

Scene scene_from_option(const std::string& option_value, const std::string& within,
                        const std::string& of) {
  std::optional<airports::AptSceneName> apt;
  try {
    apt = airports::parse_apt_scene_name(option_value);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--scene: ") + e.what());
  }
  if (!apt && (!within.empty() || !of.empty())) {
    throw UsageError("--within and --of go with --scene PATH:* (an apt.dat's airports)");
  }
  if (apt) {
    std::optional<airports::LatLon> centre;
    double radius_m = 0.0;
    if (apt->icao == "*") {
      if (within.empty() || of.empty()) {
        throw UsageError("--scene " + option_value + ": give --within DISTANCE and --of LAT,LON");
      }
      radius_m = parse_option("--within", within, parse_length).value();
      double lat = 0.0, lon = 0.0;
      char tail = 0;
      if (std::sscanf(of.c_str(), "%lf,%lf%c", &lat, &lon, &tail) != 2 || !(std::fabs(lat) <= 90) ||
          !(std::fabs(lon) <= 180)) {
        throw UsageError("--of '" + of + "': give LAT,LON in degrees (-90..90, -180..180)");
      }
      centre = airports::LatLon{lat, lon};
    } else if (!within.empty() || !of.empty()) {
      throw UsageError("--within and --of go with --scene PATH:* (every airport around a point)");
    }
    try {
      return airports::load_apt_scene(*apt, centre, radius_m);
    } catch (const airports::AptDatError& e) {
      throw UsageError(std::string("--scene: ") + e.what());
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--scene: ") + e.what());
    }
  }
  try {
    return option_value == "default" ? default_scene() : load_scene(option_value);
  } catch (const SceneError& e) {
    throw UsageError(std::string("--scene: ") + e.what());
  }
}

void add_scene_options(CLI::App& cmd, std::string& scene, std::string& within, std::string& of,
                       const std::string& help) {
  cmd.add_option("--scene", scene, help)->capture_default_str();
  cmd.add_option("--within", within,
                 "with --scene PATH:*: every airport whose reference point lies within this "
                 "distance (m, km, nm) of --of");
  cmd.add_option("--of", of, "with --scene PATH:*: the point, LAT,LON in degrees (WGS-84)");
}

void SceneArgs::add(CLI::App& cmd, const std::string& help) {
  add_scene_options(cmd, scene, within, of, help.empty() ? std::string(kSceneHelp) : help);
}

Scene SceneArgs::load() const {
  return scene_from_option(scene, within, of);
}

Scene scene_from_options(const std::string& scene_option, const std::string& overrides_option,
                         const std::string& within, const std::string& of) {
  Scene scene = scene_from_option(scene_option, within, of);
  if (overrides_option.empty()) return scene;
  try {
    return apply_light_overrides(scene, load_light_overrides(overrides_option));
  } catch (const std::exception& e) {  // LightOverridesError, or a value a light cannot take
    throw UsageError(std::string("--light-overrides: ") + e.what());
  }
}

PipelineSetup ConditionArgs::resolve() const {
  PipelineSetup p;
  p.scene = scene_from_options(scene, light_overrides, scene_within, scene_of);
  p.threshold = threshold.build();
  p.inputs = inputs(p.scene);
  p.conditions = resolve_or_usage(p.scene, *p.threshold, p.inputs);
  // The eye.
  if (!eye.empty() && !eye_distance.empty()) {
    throw UsageError("--eye: give --eye with --heading, or --eye-distance, not both");
  }
  if (!eye.empty()) {
    if (heading.empty()) throw UsageError("--heading: required with --eye (degrees east of north)");
    const std::vector<double> xyz = parse_triple("--eye", eye);
    p.eye.east_m = xyz[0], p.eye.north_m = xyz[1], p.eye.up_m = xyz[2];
    p.eye.heading_deg = parse_option("--heading", heading, parse_degrees);
    p.eye.pitch_deg = parse_option("--pitch", pitch, parse_degrees);
    if (std::fabs(p.eye.pitch_deg) > 90.0) throw UsageError("--pitch: outside -90..90 degrees");
  } else {
    if (p.scene.runway_ends.empty()) {
      throw UsageError("--eye: the scene has no runway, so give --eye x,y,z --heading D");
    }
    // Zero needs no unit ("--eye-distance 0": on the runway).
    const Metres distance = eye_distance.empty() || eye_distance == "0"
                                ? Metres(0.0)
                                : parse_option("--eye-distance", eye_distance, parse_elevation);
    try {
      p.eye = eye_on_approach(p.scene.runway_ends[p.conditions.runway_end], distance);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--eye-distance: ") + e.what());
    }
  }
  p.channels = side_by_side_channels(channels);
  return p;
}

Json conditions_json(const PipelineSetup& p) {
  const Conditions& c = p.conditions;
  Json out;
  out["scene"] = p.scene.name;
  out["rvr_m"] = c.rvr.value();
  out["sigma_per_m"] = c.extinction.sigma.value();
  out["mor_m"] = c.extinction.mor.value();
  out["governing"] = std::string(to_string(c.extinction.governing));
  out["background_cd_m2"] = c.background.value();
  out["threshold_model"] = std::string(p.threshold->name());
  out["threshold_lx"] = c.extinction.threshold.value();
  out["light_step"] = c.light_steps.all;
  if (!c.light_steps.uniform()) {
    Json circuits;
    for (std::size_t i = 0; i < p.scene.step_groups.size(); ++i) {
      circuits[p.scene.step_groups[i]] = c.light_steps.of(static_cast<int>(i));
    }
    out["circuit_steps"] = circuits;
  }
  out["instrument_light_cd"] = c.instrument_intensity.value();
  out["runway"] = p.scene.runway_ends.empty() ? "" : p.scene.runway_ends[c.runway_end].designator;
  out["eye"] = {{"east_m", p.eye.east_m},
                {"north_m", p.eye.north_m},
                {"up_m", p.eye.up_m},
                {"heading_deg", p.eye.heading_deg},
                {"pitch_deg", p.eye.pitch_deg}};
  if (c.sky) out["sky"] = sky_json(*c.sky);
  out["visibility_mode"] = std::string(to_string(c.visibility_mode));
  if (c.visibility_mode == VisibilityMode::flight) {
    out["coalesce_arcmin"] = p.inputs.coalesce_arcmin;
    out["coalesced_lights"] = c.coalesced_lights;
  }
  if (c.fog) {
    out["fog"] = {{"top_m", c.fog->top.value()},
                  {"transition", std::string(to_string(c.fog->transition))},
                  {"transition_m", c.fog->transition_m.value()},
                  {"fog_sigma_per_m", c.fog->fog_sigma.value()},
                  {"air_sigma_per_m", c.fog->air_sigma.value()},
                  {"instrument_height_m", p.inputs.instrument_height.value()},
                  {"ground_up_m", c.ground_up_m}};
  }
  return out;
}

}  // namespace caligo::cli
