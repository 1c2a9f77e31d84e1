// A viewer script (`caligo view --script F`): timed UI actions, so that every feature of the
// window can be driven headless. Format in docs/viewer.md: one action a line,
//   TIME ACTION [ARGUMENTS]      e.g.  0 rvr 1800ft   ·   2.5 pick 960 540 1   ·   3 screenshot
//   a.png
// TIME in seconds of session time (a trailing "s" allowed), never decreasing; `#` starts a
// comment. With --offscreen the session clock jumps from one action to the next (nothing waits
// on the wall clock); in a window it runs in real time.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "caligo/core/time.hpp"
#include "caligo/core/units.hpp"
#include "caligo/emulator/emulator.hpp"

namespace caligo::viewer {

// "file:line: what".
class ScriptError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class ActionKind : std::uint8_t {
  rvr,         // rvr LENGTH          the instructor's RVR (1800ft, 550m)
  time,        // time ISO8601        the time of day (the sky at the scene's origin)
  background,  // background CD_M2    the horizon luminance, overriding the sky's
  step,        // step STEPS          light steps: 5, or approach=5,edge=4,...
  mode,        // mode raster|calligraphic|mixed|split
  eye,         // eye E,N,U           the eye in scene metres (east, north, up)
  heading,     // heading DEG         the eye's true heading
  pitch,       // pitch DEG
  forward,     // forward LENGTH      the eye moved along its heading (negative: back)
  climb,       // climb LENGTH        the eye moved up (negative: down)
  channel,     // channel K|all       one channel (0-based) or all side by side
  view,        // view display|visibility   the emulated display, or false-colour V_d
  pick,        // pick X Y [K]        the light under display pixel (X, Y) of channel K (default 0)
  screenshot,  // screenshot PATH     the window's framebuffer as PNG
  play,        // play                the timeline runs
  pause,       // pause               it stops
  seek,        // seek SECONDS        timeline time
  quit,        // quit                ends the session (the last action ends it too)
  // The refinement tools (the paper's Figs. 8 and 9):
  threshold_point,   // threshold-point K LOG_B LOG_E   move control point K (from 1)
  threshold_add,     // threshold-add LOG_B LOG_E       a control point more
  threshold_remove,  // threshold-remove K
  light,             // light KIND|id=ID PROPERTY VALUE   candela, lens (m), beam-h, beam-v (deg)
  undo,              // undo                            the last edit
  redo,              // redo
  save_threshold,    // save-threshold PATH             the curve as a calibration TOML
  save_lights,       // save-lights PATH                the light properties as overrides TOML
  load_threshold,    // load-threshold PATH
  load_lights,       // load-lights PATH
  dump_lights,       // dump-lights PATH                every light's measurement as JSON
};
std::string_view to_string(ActionKind kind);

struct ScriptAction {
  double t_s = 0.0;
  ActionKind kind = ActionKind::quit;
  int line = 0;
  std::string text;    // step, screenshot path
  double value = 0.0;  // rvr, forward, climb (m); background; heading, pitch; seek
  double east_m = 0, north_m = 0, up_m = 0;  // eye
  double x_px = 0, y_px = 0;                 // pick
  int channel = -1;                          // channel, pick (-1: all / default)
  std::optional<UtcTime> time;               // time
  emulator::DrawMode mode = emulator::DrawMode::mixed;
  bool visibility_view = false;  // view
  int point = 1;                 // threshold-point, threshold-remove: from 1, lowest B first
  double log10_background = 0.0, log10_threshold = 0.0;  // threshold-point, threshold-add
  std::string property;                                  // light: candela, lens, beam-h, beam-v
  bool by_id = false;                                    // light: id=ID (else a kind, in `text`)
  std::uint32_t light_id = 0;
};

struct Script {
  std::string name;
  std::vector<ScriptAction> actions;  // in time order
};

Script parse_script(std::string_view text, const std::string& name);
Script load_script(const std::string& path);  // ScriptError naming the file when unreadable

}  // namespace caligo::viewer
