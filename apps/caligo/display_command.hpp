#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "caligo/calligraphic/projector.hpp"
#include "caligo/core/view.hpp"
#include "caligo/raster/display.hpp"

namespace caligo::cli {

// The profile a --display option names: a TOML file or "default"; errors become UsageError.
raster::DisplayProfile display_from_option(const std::string& option_value);

// The calligraphic projector of a --display option: the [calligraphic] table of the file, or the
// embedded default for "default"; UsageError when the file has none or it is wrong.
calligraphic::CalligraphicProjector projector_from_option(const std::string& option_value);

// `count` channels side by side, each a display of this profile: its field of view and resolution.
std::vector<Channel> channels_of_display(const raster::DisplayProfile& display, int count);

// Registers `caligo display-threshold`: the display luminance at threshold on a display profile.
void add_display_command(CLI::App& app);

}  // namespace caligo::cli
