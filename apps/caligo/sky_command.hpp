#pragma once

#include <CLI/CLI.hpp>

namespace caligo::cli {

// Registers `caligo sky`: sun, moon, illuminance and background luminance at a place and time,
// or as a series over an interval.
void add_sky_command(CLI::App& app);

}  // namespace caligo::cli
