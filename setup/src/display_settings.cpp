#include "caligo/setup/display_settings.hpp"

#include <stdexcept>

#include "caligo/host/link_factory.hpp"
#include "caligo/setup/settings.hpp"

namespace caligo::setup {

host::DisplaySetup load_display_setting(const std::string& value) {
  return read_setting("--display", value, host::load_display_setup);
}

const calligraphic::CalligraphicProjector& require_projector_setting(
    const host::DisplaySetup& display) {
  try {
    return display.require_projector();
  } catch (const host::DisplaySetupError& e) {
    throw setting_error("--display", e.what());
  }
}

std::unique_ptr<host::HybridHost> make_pipeline_host(
    PipelineSetup& setup, const raster::DisplayProfile& display,
    std::optional<calligraphic::CalligraphicProjector> projector, int channel_count,
    host::HostOptions options, int only_channel) {
  setup.channels = raster::display_channels(display, channel_count);
  if (only_channel >= 0) {
    setup.channels = {setup.channels.at(static_cast<std::size_t>(only_channel))};
  }
  try {
    return std::make_unique<host::HybridHost>(setup.scene, setup.channels, display,
                                              std::move(projector), *setup.threshold, options);
  } catch (const std::invalid_argument& e) {
    throw setting_error("--display", e.what());
  }
}

std::vector<std::unique_ptr<host::FieldLink>> open_projector_setting(
    const std::vector<std::string>& urls, std::size_t channels, const host::DisplaySetup& display) {
  try {
    return host::open_field_links(urls, channels, display);
  } catch (const host::LinkError& e) {
    throw setting_error("--projector", e.what());
  } catch (const host::DisplaySetupError& e) {
    throw setting_error("--display", e.what());
  }
}

}  // namespace caligo::setup
