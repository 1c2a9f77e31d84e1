// The display and projectors of a pipeline from a user's settings: --display read once into its
// profile, projector and DAC (host/display_setup.hpp), the hybrid host a pipeline command runs
// on it, and the --projector links; each error a SettingError naming the option.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "caligo/calligraphic/projector.hpp"
#include "caligo/host/display_setup.hpp"
#include "caligo/host/field_link.hpp"
#include "caligo/host/hybrid_host.hpp"
#include "caligo/raster/display.hpp"
#include "caligo/setup/pipeline_setup.hpp"

namespace caligo::setup {

// The display a --display names (a TOML file or "default").
host::DisplaySetup load_display_setting(const std::string& value);
// Its calligraphic projector: "--display: FILE has no [calligraphic] table" without one.
const calligraphic::CalligraphicProjector& require_projector_setting(
    const host::DisplaySetup& display);

// `channel_count` channels of `display` side by side (also written to setup.channels), drawing on
// `projector` where there is one; with `only_channel` (0-based) that channel of the layout alone
// (one channel of a multi-machine visual system).
std::unique_ptr<host::HybridHost> make_pipeline_host(
    PipelineSetup& setup, const raster::DisplayProfile& display,
    std::optional<calligraphic::CalligraphicProjector> projector, int channel_count,
    host::HostOptions options = {}, int only_channel = -1);

// A link to each --projector URL, in channel order, in `channels` slots (null where a channel has
// none): host::open_field_links, its errors naming --projector (or --display).
std::vector<std::unique_ptr<host::FieldLink>> open_projector_setting(
    const std::vector<std::string>& urls, std::size_t channels, const host::DisplaySetup& display);

}  // namespace caligo::setup
