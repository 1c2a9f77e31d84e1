#include "caligo/viewer/view_settings.hpp"

#include <cstdio>
#include <cstdlib>

#include "caligo/core/light_overrides.hpp"
#include "caligo/host/display_setup.hpp"
#include "caligo/setup/settings.hpp"

namespace caligo::viewer {

ViewStart view_start(const setup::ConditionSettings& conditions, const ViewSettings& view) {
  ViewStart start{conditions.resolve(), {}, {}};
  ViewerSetup& s = start.setup;
  if (!view.timeline.empty()) {
    s.timeline = setup::read_setting("--timeline", view.timeline, host::ConditionTimeline::load);
  }
  s.mode = setup::read_setting("--mode", view.mode, emulator::parse_draw_mode);
  if (view.fields < 1 || view.fields > 64)
    throw setup::setting_error("--fields", "must lie in 1..64");
  WindowOptions& w = start.window;
  if (std::sscanf(view.window.c_str(), "%dx%d", &w.width_px, &w.height_px) != 2 ||
      w.width_px < 16 || w.height_px < 16 || w.width_px > 16384 || w.height_px > 16384) {
    throw setup::setting_error("--window",
                               "must be WIDTHxHEIGHT, 16..16384 pixels a side, e.g. 1600x900");
  }
  w.visible = !view.offscreen;
  s.scene =
      setup::load_scene_setting(conditions.scene, conditions.scene_within, conditions.scene_of);
  s.scene_name = conditions.scene;
  if (!conditions.light_overrides.empty()) {
    s.overrides =
        setup::read_setting("--light-overrides", conditions.light_overrides, load_light_overrides);
  }
  s.author = view.author;
  if (s.author.empty()) {
    const char* user = std::getenv("USER");
    s.author = user != nullptr ? user : "caligo view";
  }
  const host::DisplaySetup display =
      setup::read_setting("--display", view.display, host::load_display_setup);
  s.display = display.profile;
  s.projector = setup::read_setting(
      "--display", view.display, [&](const std::string&) { return display.require_projector(); });
  s.threshold = start.pipeline.threshold.get();
  s.inputs = start.pipeline.inputs;
  s.eye = start.pipeline.eye;
  s.channels = conditions.channels;
  s.integration_fields = view.fields;
  return start;
}

}  // namespace caligo::viewer
