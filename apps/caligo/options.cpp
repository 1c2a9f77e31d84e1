#include "options.hpp"

#include <charconv>
#include <cmath>
#include <csignal>
#include <iostream>

namespace caligo::cli {

double parse_positive_number(std::string_view option, const std::string& text) {
  double v = 0.0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || ptr != last || ptr == first) {
    throw UsageError(std::string(option) + ": '" + text + "' is not a number");
  }
  if (!std::isfinite(v) || !(v > 0.0)) {
    throw UsageError(std::string(option) + ": '" + text + "' must be finite and > 0");
  }
  return v;
}

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop = true;
}

}  // namespace

void print_result(const Json& doc, bool json) {
  if (json) {
    std::cout << doc.dump(2) << "\n";
    return;
  }
  std::cout << result_text(doc);
}

const std::atomic<bool>& stop_on_signals() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return g_stop;
}

std::ofstream open_output(std::string_view option, const std::string& path) {
  std::ofstream out;
  if (path.empty()) return out;
  out.open(path);
  if (!out) throw UsageError(std::string(option) + ": cannot write " + path);
  return out;
}

void add_threshold_options(CLI::App& cmd, setup::ThresholdSettings& s,
                           const std::string& option_name, bool required,
                           const std::string& default_model) {
  s.model = default_model;
  auto* opt = cmd.add_option(option_name, s.model,
                             "visual threshold function: faa, icao, custom (needs "
                             "--calibration) or blackwell")
                  ->check(CLI::IsMember({"faa", "icao", "custom", "blackwell"}));
  if (required) {
    opt->required();
  } else {
    opt->capture_default_str();
  }
  cmd.add_option("--calibration", s.calibration,
                 "TOML calibration file of the custom threshold (docs/threshold-calibration.md)");
  cmd.add_option("--field-factor", s.field_factor,
                 "blackwell only: multiple of Blackwell's laboratory threshold (1 = laboratory)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd.add_option("--night-switch", s.night_switch,
                 "faa/icao: where the night limit takes over: 'continuous' (where the day "
                 "curve falls to it) or a background luminance below which it applies (2fL: "
                 "the FAA photometer's switch, the paper's worked example)")
      ->capture_default_str();
}

void add_light_options(CLI::App& cmd, setup::LightSettings& s, bool required,
                       const std::string& default_light, bool by_circuit) {
  s.light = default_light;
  auto* opt = cmd.add_option("--light", s.light,
                             "runway light intensity toward the observer at step 5 (cd, kcd)");
  if (required) {
    opt->required();
  } else {
    opt->capture_default_str();
  }
  if (by_circuit) {
    cmd.add_option("--step", s.circuit_steps,
                   "light step 1..5 of every circuit (5 = brightest; 100/25/5/1/0.2 %), or "
                   "per circuit: approach=5,edge=4,centreline=3,tdz=3 (the rest at 5, or at a "
                   "bare step among them)")
        ->capture_default_str();
    return;
  }
  cmd.add_option("--step", s.step, "runway light step 1..5 (5 = brightest; 100/25/5/1/0.2 %)")
      ->capture_default_str()
      ->check(CLI::Range(1, 5));
}

void add_instrument_options(CLI::App& cmd, setup::InstrumentSettings& s) {
  cmd.add_flag("--koschmieder-cutoff", s.cutoff,
               "apply the FAA rule that zeroes Koschmieder's range below 2 fL (off by default)");
}

void add_sky_options(CLI::App& cmd, setup::SkySettings& s, bool with_time) {
  cmd.add_option("--lat", s.lat, "observer latitude, degrees north (-90..90)");
  cmd.add_option("--lon", s.lon, "observer longitude, degrees east (-180..180)");
  if (with_time) {
    cmd.add_option("--time", s.time, "instant, ISO 8601 with Z or an offset (2026-12-13T16:30Z)");
  }
  cmd.add_option("--elevation", s.elevation, "observer elevation (m, ft)")->capture_default_str();
  cmd.add_option("--pressure", s.pressure, "air pressure for refraction (hPa, mbar; 0 = none)")
      ->capture_default_str();
  cmd.add_option("--temperature", s.temperature, "air temperature for refraction (C, K, F)")
      ->capture_default_str();
  cmd.add_option("--sky", s.sky,
                 "sky condition: clear, thin, overcast, stratus or a divisor N >= 1")
      ->capture_default_str();
  cmd.add_option("--background-model", s.background_model,
                 "background luminance from the illuminance: overcast-horizon (CIE overcast sky "
                 "at the horizon, B = 3E/7pi), uniform (CIE uniform sky, B = E/pi) or ratio:K "
                 "(B = K E, K in cd/m2 per lx)")
      ->capture_default_str();
  cmd.add_option("--delta-t", s.delta_t,
                 "TT - UT in seconds (default: Espenak & Meeus polynomials)");
}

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
  add_sky_options(cmd, sky);
  add_threshold_options(cmd, threshold, "--threshold", false);
  add_light_options(cmd, light, false, "", true);
  add_instrument_options(cmd, instrument);
  add_fog_options(cmd, fog);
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

void add_fog_options(CLI::App& cmd, setup::FogSettings& s) {
  cmd.add_option("--fog-top", s.top,
                 "fog with height: a ground-fog layer this deep (m, ft), the RVR fixing its "
                 "extinction at the instrument; clearer air above (default: one extinction "
                 "everywhere)");
  cmd.add_option("--fog-transition", s.transition,
                 "with --fog-top: how the layer thins above its top, linear or exponential")
      ->capture_default_str()
      ->check(CLI::IsMember({"linear", "exponential"}));
  cmd.add_option("--fog-transition-depth", s.transition_depth,
                 "with --fog-top: the transition's depth (linear) or scale height (exponential)")
      ->capture_default_str();
  cmd.add_option("--fog-air-visibility", s.air_visibility,
                 "with --fog-top: the meteorological optical range of the air above the layer")
      ->capture_default_str();
  cmd.add_option("--instrument-height", s.instrument_height,
                 "with --fog-top: the RVR instrument's height above the runway")
      ->capture_default_str();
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

}  // namespace caligo::cli
