// `caligo view`: the window onto the emulated hybrid display, with the GPU raster path, driven by
// hand or by a script (docs/viewer.md). Each script action's result is printed as one JSON line
// on stdout (picks, screenshots, the overlay after it).

#include "commands.hpp"
#include "options.hpp"

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "caligo/core/light_overrides.hpp"
#include "caligo/emulator/results.hpp"
#include "caligo/host/timeline.hpp"
#include "caligo/raster/image_io.hpp"
#include "caligo/viewer/viewer.hpp"

namespace caligo::cli {
namespace {

struct ViewArgs {
  ConditionArgs conditions;
  std::string display = "default";
  std::string timeline, script, screenshot;
  std::string mode = "mixed";
  bool offscreen = false;
  int fields = 8;
  std::string window = "1600x900";
  std::string author;
};

Json overlay_json(const viewer::Overlay& o) {
  Json j;
  j["t_s"] = o.t_s;
  j["mode"] = std::string(emulator::to_string(o.mode));
  j["rvr_set_m"] = o.rvr_set_m;
  j["rvr_seen_m"] = o.rvr_seen_m;
  j["farthest_seen_m"] = emulator::farthest_result(o.farthest_seen_m);
  j["lights_drawn"] = o.lights_drawn;
  j["lights_seen"] = o.lights_seen;
  j["raster_lights"] = o.raster_lights;
  j["calligraphic_lights"] = o.calligraphic_lights;
  j["emulate_s"] = o.emulate_s;
  return j;
}

Json pick_json(const viewer::Pick& p) {
  Json j;
  j["found"] = p.found;
  j["channel"] = p.channel;
  j["x_px"] = p.x_px;
  j["y_px"] = p.y_px;
  if (!p.found) return j;
  const emulator::LightMeasurement& m = p.light;
  j["id"] = m.id;
  j["kind"] = std::string(to_string(m.kind));
  j["path"] = std::string(to_string(m.path));
  j["distance_m"] = m.range_m;
  j["illuminance_lx"] = p.illuminance_lx;
  j["visibility"] = m.visibility;
  j["delivered_lx"] = m.delivered_lx;
  j["background_cd_m2"] = m.background_cd_m2;
  j["display_visibility"] = m.display_visibility;
  j["seen"] = m.seen;
  j["resolved"] = m.resolved;
  j["sigma_px"] = p.sigma_px;
  j["radius_px"] = p.radius_px;
  j["fwhm_arcmin"] = p.fwhm_arcmin;
  if (m.path == DisplayPath::calligraphic) j["dwell_s"] = p.dwell_s;
  j["offset_px"] = p.distance_px;
  return j;
}

}  // namespace

namespace {

void view_command(const ViewArgs& args) {
  viewer::ViewerSetup setup;
  PipelineSetup pipeline = args.conditions.resolve();
  std::optional<viewer::Script> script;
  try {
    if (!args.script.empty()) script = viewer::load_script(args.script);
  } catch (const viewer::ScriptError& e) {
    throw UsageError(std::string("--script: ") + e.what());
  }
  if (!args.timeline.empty()) {
    try {
      setup.timeline = host::ConditionTimeline::load(args.timeline);
    } catch (const std::exception& e) {
      throw UsageError(std::string("--timeline: ") + e.what());
    }
  }
  try {
    setup.mode = emulator::parse_draw_mode(args.mode);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--mode: ") + e.what());
  }
  if (args.fields < 1 || args.fields > 64) throw UsageError("--fields: must lie in 1..64");
  viewer::WindowOptions window;
  if (std::sscanf(args.window.c_str(), "%dx%d", &window.width_px, &window.height_px) != 2 ||
      window.width_px < 16 || window.height_px < 16 || window.width_px > 16384 ||
      window.height_px > 16384) {
    throw UsageError("--window: must be WIDTHxHEIGHT, 16..16384 pixels a side, e.g. 1600x900");
  }
  window.visible = !args.offscreen;
  // The scene as loaded and the overrides apart: the light tool edits them over the scene.
  setup.scene = setup::load_scene_setting(args.conditions.scene, args.conditions.scene_within,
                                          args.conditions.scene_of);
  setup.scene_name = args.conditions.scene;
  if (!args.conditions.light_overrides.empty()) {
    try {
      setup.overrides = load_light_overrides(args.conditions.light_overrides);
    } catch (const LightOverridesError& e) {
      throw UsageError(std::string("--light-overrides: ") + e.what());
    }
  }
  setup.author = args.author;
  if (setup.author.empty()) {
    const char* user = std::getenv("USER");
    setup.author = user != nullptr ? user : "caligo view";
  }
  const host::DisplaySetup display = display_setup_from_option(args.display);
  setup.display = display.profile;
  setup.projector = projector_of(display);
  setup.threshold = pipeline.threshold.get();
  setup.inputs = pipeline.inputs;
  setup.eye = pipeline.eye;
  setup.channels = args.conditions.channels;
  setup.integration_fields = args.fields;
  try {
    viewer::Viewer v(std::move(setup), window);
    std::fprintf(stderr, "caligo view: OpenGL %s on %s\n", v.window().version().c_str(),
                 v.window().renderer().c_str());
    v.run(
        script,
        [](const viewer::ViewerEvent& e) {
          Json j;
          j["t_s"] = e.t_s;
          j["line"] = e.line;
          j["action"] = std::string(viewer::to_string(e.kind));
          if (e.pick) j["pick"] = pick_json(*e.pick);
          if (!e.path.empty() && e.width_px > 0) {
            j["screenshot"] = e.path;
            j["width_px"] = e.width_px;
            j["height_px"] = e.height_px;
          }
          if (!e.error.empty()) j["error"] = e.error;
          if (!e.path.empty() && e.width_px == 0 && e.verification == nullptr) {
            j["file"] = e.path;
          }
          if (e.verification != nullptr) {
            Json modes;
            modes[std::string(emulator::to_string(e.verification->mode))] =
                emulator::measurements_result(*e.verification);
            write_text(e.path, modes.dump(1) + "\n", "dump-lights");
            j["lights"] = e.path;
          }
          j["overlay"] = overlay_json(e.overlay);
          std::cout << j.dump() << "\n" << std::flush;
        },
        args.screenshot);
  } catch (const viewer::ViewerError& e) {
    throw UsageError(e.what());
  } catch (const viewer::ScriptError& e) {
    throw UsageError(std::string("--script: ") + e.what());
  } catch (const raster::ImageError& e) {
    throw UsageError(e.what());
  }
}

}  // namespace

void add_view_command(CLI::App& app) {
  auto args = std::make_shared<ViewArgs>();
  CLI::App* cmd = app.add_subcommand(
      "view",
      "a live window onto the emulated hybrid display: the raster path on the GPU (OpenGL 3.3), "
      "the beam's spots, V_d per light; fly the eye, change the RVR, pick lights "
      "(docs/viewer.md)");
  args->conditions.add(*cmd);
  cmd->add_option("--display", args->display,
                  "display profile (TOML, docs/display-format.md) or 'default'")
      ->capture_default_str();
  cmd->add_option("--timeline", args->timeline,
                  "conditions over time: RVR, background, light step (TOML, docs/timeline.md)");
  cmd->add_option("--mode", args->mode, "drawing: raster, calligraphic, mixed or split")
      ->capture_default_str();
  cmd->add_option("--fields", args->fields,
                  "fields of video the eye integrates per frame (the emulator's, 1..64)")
      ->capture_default_str();
  cmd->add_option("--window", args->window, "window size, WIDTHxHEIGHT pixels")
      ->capture_default_str();
  cmd->add_flag("--offscreen", args->offscreen,
                "a hidden window: with --script the clock jumps from action to action; "
                "without, one frame (for --screenshot) and exit");
  cmd->add_option("--script", args->script,
                  "timed UI actions to run (docs/viewer.md); each one's result as a JSON line");
  cmd->add_option("--screenshot", args->screenshot,
                  "write the window as PNG when the session ends");
  cmd->add_option("--author", args->author,
                  "who refines: recorded in the [history] of the threshold and light files saved "
                  "(default: $USER)");
  cmd->callback([args] { view_command(*args); });
}

}  // namespace caligo::cli
