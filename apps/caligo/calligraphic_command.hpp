#pragma once

#include <span>
#include <vector>

#include <CLI/CLI.hpp>

#include "caligo/core/scheduler.hpp"
#include "caligo/raster/display.hpp"
#include "condition_args.hpp"

namespace caligo::cli {

// Registers `caligo calligraphic`: one calligraphic field per channel (docs/calligraphic.md).
void add_calligraphic_command(CLI::App& app);
// Registers `caligo ilda info`: what an ILDA file holds.
void add_ilda_command(CLI::App& app);

}  // namespace caligo::cli
