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
#include "caligo/viewer/results.hpp"
#include "caligo/viewer/view_settings.hpp"
#include "caligo/viewer/viewer.hpp"

namespace caligo::cli {
namespace {

struct ViewArgs {
  ConditionArgs conditions;
  viewer::ViewSettings view;
  std::string script, screenshot;
};

void view_command(const ViewArgs& args) {
  viewer::ViewStart start = viewer::view_start(args.conditions, args.view);
  std::optional<viewer::Script> script;
  if (!args.script.empty()) script = parse_option("--script", args.script, viewer::load_script);
  try {
    viewer::Viewer v(std::move(start.setup), start.window);
    std::fprintf(stderr, "caligo view: OpenGL %s on %s\n", v.window().version().c_str(),
                 v.window().renderer().c_str());
    v.run(
        script,
        [](const viewer::ViewerEvent& e) {
          if (e.verification != nullptr) {
            write_text(e.path, emulator::lights_by_mode_result({e.verification, 1}).dump(1) + "\n",
                       "dump-lights");
          }
          std::cout << viewer::event_result(e).dump() << "\n" << std::flush;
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
  cmd->add_option("--display", args->view.display,
                  "display profile (TOML, docs/display-format.md) or 'default'")
      ->capture_default_str();
  cmd->add_option("--timeline", args->view.timeline,
                  "conditions over time: RVR, background, light step (TOML, docs/timeline.md)");
  cmd->add_option("--mode", args->view.mode, "drawing: raster, calligraphic, mixed or split")
      ->capture_default_str();
  cmd->add_option("--fields", args->view.fields,
                  "fields of video the eye integrates per frame (the emulator's, 1..64)")
      ->capture_default_str();
  cmd->add_option("--window", args->view.window, "window size, WIDTHxHEIGHT pixels")
      ->capture_default_str();
  cmd->add_flag("--offscreen", args->view.offscreen,
                "a hidden window: with --script the clock jumps from action to action; "
                "without, one frame (for --screenshot) and exit");
  cmd->add_option("--script", args->script,
                  "timed UI actions to run (docs/viewer.md); each one's result as a JSON line");
  cmd->add_option("--screenshot", args->screenshot,
                  "write the window as PNG when the session ends");
  cmd->add_option("--author", args->view.author,
                  "who refines: recorded in the [history] of the threshold and light files saved "
                  "(default: $USER)");
  cmd->callback([args] { view_command(*args); });
}

}  // namespace caligo::cli
