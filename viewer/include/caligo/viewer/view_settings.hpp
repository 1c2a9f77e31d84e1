// `caligo view` from a user's settings (setup/settings.hpp: options as the command line spells
// them): the pipeline's conditions, and the display, timeline, drawing mode, window and author of
// the session — read into the viewer's setup and its window, each error a SettingError naming
// its option.
#pragma once

#include <string>

#include "caligo/setup/pipeline_setup.hpp"
#include "caligo/viewer/gl_window.hpp"
#include "caligo/viewer/viewer.hpp"

namespace caligo::viewer {

struct ViewSettings {
  std::string display = "default";  // a display file with its [calligraphic] table, or 'default'
  std::string timeline;             // conditions over time (docs/timeline.md)
  std::string mode = "mixed";       // raster, calligraphic, mixed or split
  int fields = 8;                   // fields the eye integrates a frame, 1..64
  std::string window = "1600x900";  // WIDTHxHEIGHT, 16..16384 a side
  bool offscreen = false;           // a hidden window
  std::string author;               // who refines (empty: $USER, else "caligo view")
};

// What a session starts from. `pipeline` owns the threshold `setup` points to.
struct ViewStart {
  setup::PipelineSetup pipeline;
  ViewerSetup setup;
  WindowOptions window;
};
// The scene is kept as loaded with its light overrides apart (the light tool edits them).
ViewStart view_start(const setup::ConditionSettings& conditions, const ViewSettings& view);

}  // namespace caligo::viewer
