#include "caligo/setup/pipeline_setup.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "caligo/airports/airport_scene.hpp"
#include "caligo/core/light_overrides.hpp"

namespace caligo::setup {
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
      throw setting_error(option, "'" + text + "' is not x,y,z in metres (three numbers)");
    }
  }
  if (v.size() != 3) throw setting_error(option, "'" + text + "' is not x,y,z (three numbers)");
  return v;
}

// PATH:*'s point: --of LAT,LON in degrees.
airports::LatLon point_of(const std::string& of) {
  double lat = 0.0, lon = 0.0;
  char tail = 0;
  if (std::sscanf(of.c_str(), "%lf,%lf%c", &lat, &lon, &tail) != 2 || !(std::fabs(lat) <= 90) ||
      !(std::fabs(lon) <= 180)) {
    throw SettingError("--of", "--of '" + of + "': give LAT,LON in degrees (-90..90, -180..180)");
  }
  return airports::LatLon{lat, lon};
}

Scene load_apt_scene(const airports::AptSceneName& apt, const std::string& scene,
                     const std::string& within, const std::string& of) {
  std::optional<airports::LatLon> centre;
  double radius_m = 0.0;
  if (apt.icao == "*") {  // every airport of the apt.dat within `within` of `of`
    if (within.empty() || of.empty()) {
      throw SettingError("--scene",
                         "--scene " + scene + ": give --within DISTANCE and --of LAT,LON");
    }
    radius_m = read_setting("--within", within, parse_length).value();
    centre = point_of(of);
  } else if (!within.empty() || !of.empty()) {
    throw SettingError("--within",
                       "--within and --of go with --scene PATH:* (every airport around a point)");
  }
  try {
    return airports::load_apt_scene(apt, centre, radius_m);
  } catch (const airports::AptDatError& e) {
    throw setting_error("--scene", e.what());
  } catch (const std::invalid_argument& e) {
    throw setting_error("--scene", e.what());
  }
}

// The eye a setup's settings place: --eye with --heading/--pitch, or --eye-distance on the
// approach to the landing end.
EyePoint eye_of(const ConditionSettings& s, const Scene& scene, const Conditions& conditions) {
  if (!s.eye.empty() && !s.eye_distance.empty()) {
    throw setting_error("--eye", "give --eye with --heading, or --eye-distance, not both");
  }
  EyePoint eye;
  if (!s.eye.empty()) {
    if (s.heading.empty()) {
      throw setting_error("--heading", "required with --eye (degrees east of north)");
    }
    const std::vector<double> xyz = parse_triple("--eye", s.eye);
    eye.east_m = xyz[0], eye.north_m = xyz[1], eye.up_m = xyz[2];
    eye.heading_deg = read_setting("--heading", s.heading, parse_degrees);
    eye.pitch_deg = read_setting("--pitch", s.pitch, parse_degrees);
    if (std::fabs(eye.pitch_deg) > 90.0) throw setting_error("--pitch", "outside -90..90 degrees");
    return eye;
  }
  if (scene.runway_ends.empty()) {
    throw setting_error("--eye", "the scene has no runway, so give --eye x,y,z --heading D");
  }
  // Zero needs no unit ("--eye-distance 0": on the runway).
  const Metres distance = s.eye_distance.empty() || s.eye_distance == "0"
                              ? Metres(0.0)
                              : read_setting("--eye-distance", s.eye_distance, parse_elevation);
  try {
    return eye_on_approach(scene.runway_ends[conditions.runway_end], distance);
  } catch (const std::invalid_argument& e) {
    throw setting_error("--eye-distance", e.what());
  }
}

}  // namespace

Scene load_scene_setting(const std::string& scene, const std::string& within,
                         const std::string& of) {
  std::optional<airports::AptSceneName> apt;
  try {
    apt = airports::parse_apt_scene_name(scene);
  } catch (const std::invalid_argument& e) {
    throw setting_error("--scene", e.what());
  }
  if (apt) return load_apt_scene(*apt, scene, within, of);
  if (!within.empty() || !of.empty()) {
    throw SettingError("--within",
                       "--within and --of go with --scene PATH:* (an apt.dat's airports)");
  }
  try {
    return scene == "default" ? default_scene() : load_scene(scene);
  } catch (const SceneError& e) {
    throw setting_error("--scene", e.what());
  }
}

Scene load_scene_setting(const std::string& scene, const std::string& light_overrides,
                         const std::string& within, const std::string& of) {
  Scene loaded = load_scene_setting(scene, within, of);
  if (light_overrides.empty()) return loaded;
  try {
    return apply_light_overrides(loaded, load_light_overrides(light_overrides));
  } catch (const std::exception& e) {  // LightOverridesError, or a value a light cannot take
    throw setting_error("--light-overrides", e.what());
  }
}

Conditions resolve_conditions_setting(const Scene& scene, const ThresholdModel& threshold,
                                      const ConditionInputs& in) {
  try {
    return resolve_conditions(scene, threshold, in);
  } catch (const std::domain_error& e) {
    throw setting_error("--rvr", e.what());
  } catch (const FogError& e) {
    throw setting_error("--fog-top", e.what());
  } catch (const std::invalid_argument& e) {
    throw setting_error("--runway", e.what());
  }
}

ConditionInputs ConditionSettings::inputs(const Scene& loaded) const {
  ConditionInputs in;
  in.rvr = read_setting("--rvr", rvr, parse_length);
  if (!background.empty())
    in.background = read_setting("--background", background, parse_luminance);
  if (!sky.time.empty()) {
    in.time = sky.parse_time("--time", sky.time);
    if (!sky.lat.empty() || !sky.lon.empty()) {
      sky.require_complete(false);
      in.observer = sky.observer();
    }
    in.sky = sky.options();
  } else if (!sky.lat.empty() || !sky.lon.empty()) {
    throw SettingError("--lat", "--lat/--lon: give --time too (the sky needs a time)");
  }
  // Without a sky too: the model gives the illuminance that lights the surfaces under a fixed
  // --background (with one, sky.options() has it already).
  if (sky.time.empty()) {
    in.sky.background_model =
        read_setting("--background-model", sky.background_model, parse_background_model);
  }
  try {
    in.light_steps = parse_circuit_steps(light.circuit_steps, loaded.step_groups);
  } catch (const std::invalid_argument& e) {
    throw setting_error("--step", e.what());
  }
  in.instrument = instrument.options();
  in.runway = runway;
  in.fog = fog.shape();
  in.visibility_mode = parse_visibility_mode(visibility_mode);
  in.coalesce_arcmin = coalesce_arcmin;
  if (in.fog) {
    in.instrument_height = read_setting("--instrument-height", fog.instrument_height, parse_length);
  }
  if (!light.light.empty())
    in.instrument_light = read_setting("--light", light.light, parse_intensity);
  return in;
}

PipelineSetup ConditionSettings::resolve() const {
  PipelineSetup p;
  p.scene = load_scene_setting(scene, light_overrides, scene_within, scene_of);
  p.threshold = threshold.build();
  p.inputs = inputs(p.scene);
  p.conditions = resolve_conditions_setting(p.scene, *p.threshold, p.inputs);
  p.eye = eye_of(*this, p.scene, p.conditions);
  p.channels = side_by_side_channels(channels);
  return p;
}

Result conditions_result(const PipelineSetup& p) {
  const Conditions& c = p.conditions;
  Result out;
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
    Result circuits;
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
  if (c.sky) out["sky"] = sky_result(*c.sky);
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

}  // namespace caligo::setup
