#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "caligo/calligraphic/dac.hpp"
#include "caligo/calligraphic/projector.hpp"
#include "caligo/core/view.hpp"
#include "caligo/host/hybrid_host.hpp"
#include "caligo/raster/display.hpp"
#include "condition_args.hpp"

namespace caligo::cli {

// The profile a --display option names: a TOML file or "default"; errors become UsageError.
raster::DisplayProfile display_from_option(const std::string& option_value);

// The calligraphic projector of a --display option: the [calligraphic] table of the file, or the
// embedded default for "default"; UsageError when the file has none or it is wrong.
calligraphic::CalligraphicProjector projector_from_option(const std::string& option_value);
// The display file's laser DAC ([dac] table, docs/dac.md); the default DAC where it has none.
calligraphic::DacModel dac_from_option(const std::string& option_value);

// The projector of a --display option when it has one: the embedded default for "default", the
// file's [calligraphic] table, or none (a raster-only display); UsageError when it is wrong.
std::optional<calligraphic::CalligraphicProjector> optional_projector_from_option(
    const std::string& option_value);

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
