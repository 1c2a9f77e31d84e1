#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "caligo/calligraphic/projector.hpp"
#include "caligo/core/view.hpp"
#include "caligo/host/display_setup.hpp"
#include "caligo/host/hybrid_host.hpp"
#include "caligo/raster/display.hpp"
#include "condition_args.hpp"

namespace caligo::cli {

// The display a --display option names (a TOML file or "default"), read once: its profile,
// projector and DAC (host/display_setup.hpp); errors become UsageError "--display: ...".
host::DisplaySetup display_setup_from_option(const std::string& option_value);
// Its calligraphic projector; UsageError "--display: FILE has no [calligraphic] table" without.
const calligraphic::CalligraphicProjector& projector_of(const host::DisplaySetup& display);

// The hybrid host every pipeline command runs: `channel_count` channels of `display` side by side
// (also written to setup.channels), drawing on `projector` where there is one; with
// `only_channel` (0-based) that channel of the layout alone (one channel of a multi-machine
// visual system).
std::unique_ptr<host::HybridHost> host_of_display(
    PipelineSetup& setup, const raster::DisplayProfile& display,
    std::optional<calligraphic::CalligraphicProjector> projector, int channel_count,
    host::HostOptions options = {}, int only_channel = -1);

// Registers `caligo display-threshold`: the display luminance at threshold on a display profile.
void add_display_command(CLI::App& app);

}  // namespace caligo::cli
