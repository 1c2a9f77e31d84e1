#include "condition_args.hpp"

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
