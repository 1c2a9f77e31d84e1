#pragma once

#include <CLI/CLI.hpp>

namespace caligo::cli {

// Registers `caligo display-threshold`: the display luminance at threshold on a display profile.
void add_display_command(CLI::App& app);

}  // namespace caligo::cli
