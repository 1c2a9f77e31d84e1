#pragma once

#include <span>
#include <vector>

#include <CLI/CLI.hpp>

#include "caligo/core/scheduler.hpp"
#include "caligo/raster/display.hpp"
#include "condition_args.hpp"

namespace caligo::cli {

// The displayed background B_d at each of a channel's calligraphic lights: the raster channel's
// surfaces and fog through the display's tone map and toe (what the beam draws them over; the
// emulator takes the same from the raster renderer).
std::vector<double> displayed_backgrounds(const PipelineSetup& setup,
                                          const raster::DisplayProfile& display,
                                          const Channel& channel,
                                          std::span<const ScheduledLight> lights);

// Registers `caligo calligraphic`: one calligraphic field per channel (docs/calligraphic.md).
void add_calligraphic_command(CLI::App& app);
// Registers `caligo ilda info`: what an ILDA file holds.
void add_ilda_command(CLI::App& app);

}  // namespace caligo::cli
