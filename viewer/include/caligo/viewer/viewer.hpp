// `caligo view`: a live window onto the emulated hybrid display.
//
// Every frame the window shows is the emulator's composite (emulator/emulator.hpp) — the raster
// video rendered by the GPU raster path (gpu_raster.hpp), decoded through the display's EOTF,
// the calligraphic beam's spots added in cd/m² — measured by the verifier (V_d of every light),
// shown on the desktop monitor through the preview mapping (docs/viewer.md), or as false colour
// of V_d. The instructor's settings (RVR, time of day, light steps), the drawing mode, the eye
// and the timeline are changed from the panel, the keyboard and mouse, or a script
// (script.hpp); a pick reports the light under the cursor. The emulation runs again only when
// something it depends on changed.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "caligo/calligraphic/projector.hpp"
#include "caligo/core/conditions.hpp"
#include "caligo/core/light_overrides.hpp"
#include "caligo/core/scene.hpp"
#include "caligo/core/threshold.hpp"
#include "caligo/core/view.hpp"
#include "caligo/emulator/emulator.hpp"
#include "caligo/emulator/verifier.hpp"
#include "caligo/host/timeline.hpp"
#include "caligo/raster/display.hpp"
#include "caligo/viewer/gl_window.hpp"
#include "caligo/viewer/script.hpp"

namespace caligo::viewer {

struct ViewerSetup {
  Scene scene;                         // as loaded, before `overrides`
  LightOverrides overrides;            // the light properties refined over it (--light-overrides)
  std::string scene_name = "default";  // the files' [history] baseline
  std::string author;                  // recorded in the files saved
  raster::DisplayProfile display;
  calligraphic::CalligraphicProjector projector;
  // Must outlive the viewer. A custom curve is copied and refined; another model is used as it
  // is until the threshold tool first edits it, which starts a custom curve through it
  // (sampled at log10 B = -4..4).
  const ThresholdModel* threshold = nullptr;
  ConditionInputs inputs;  // the instructor's settings at the start
  EyePoint eye;
  int channels = 3;
  host::ConditionTimeline timeline;  // played from t = 0 (empty: the settings stay)
  emulator::DrawMode mode = emulator::DrawMode::mixed;
  int integration_fields = 8;  // fields of video the eye integrates (the emulator's)
};

// What the overlay shows: the RVR set and, per light kind, the farthest light the verifier saw
// on the composite.
struct Overlay {
  double t_s = 0.0;
  double rvr_set_m = 0.0;
  double rvr_seen_m = 0.0;  // the farthest edge light seen
  std::array<double, kLightKindCount> farthest_seen_m{};
  int lights_drawn = 0, lights_seen = 0, raster_lights = 0, calligraphic_lights = 0;
  emulator::DrawMode mode = emulator::DrawMode::mixed;
  double emulate_s = 0.0;  // the last emulation and measurement, wall clock
};

// The light under a pixel: what the verifier measured of it and how its path drew it.
struct Pick {
  bool found = false;
  int channel = 0;
  double x_px = 0.0, y_px = 0.0;  // asked for
  emulator::LightMeasurement light;
  double illuminance_lx = 0.0;  // E at the eye in the real world
  double sigma_px = 0.0;
  int radius_px = 0;
  double fwhm_arcmin = 0.0;  // its profile (raster) or beam spot (calligraphic)
  double dwell_s = 0.0;      // calligraphic: the beam's dwell
  double distance_px = 0.0;  // from the pixel asked for to the light's centre
};

// What a script action did, reported as it runs.
struct ViewerEvent {
  ActionKind kind = ActionKind::quit;
  int line = 0;
  double t_s = 0.0;
  Overlay overlay;
  std::optional<Pick> pick;
  std::string path;  // screenshot, save-*, load-*, dump-lights
  int width_px = 0, height_px = 0;
  // An edit refused (a non-monotone curve) or a file that would not load: the message (the
  // file's "file:line: key ..."); the session goes on with what it had.
  std::string error;
  // dump-lights: the current frame's measurements (valid during the callback).
  const emulator::ModeVerification* verification = nullptr;
};

class Viewer {
 public:
  // Opens the window (ViewerError: no display, no OpenGL 3.3) and builds the GPU raster path.
  Viewer(ViewerSetup setup, const WindowOptions& window);
  ~Viewer();
  Viewer(const Viewer&) = delete;
  Viewer& operator=(const Viewer&) = delete;

  // Until the window is closed, a `quit`, or (with a script) its last action; hidden and without
  // a script, one frame. Then, given `screenshot_at_end`, the window as PNG there (its event
  // reported). ScriptError for an action that cannot be done (an RVR no atmosphere gives, a
  // channel there is not), naming the script's line; ViewerError for a GL error.
  void run(const std::optional<Script>& script,
           const std::function<void(const ViewerEvent&)>& on_event,
           const std::string& screenshot_at_end = {});

  // The light nearest display pixel (x, y) of `channel` within its footprint (found = false
  // when none); the current frame's.
  [[nodiscard]] Pick pick(int channel, double x_px, double y_px);
  [[nodiscard]] const Overlay& overlay();
  [[nodiscard]] const GlWindow& window() const;
  // The threshold model the display is calibrated to now (the refined curve once edited).
  [[nodiscard]] const ThresholdModel& threshold() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace caligo::viewer
