#include "caligo/host/display_setup.hpp"

#include "caligo/core/toml_reader.hpp"

namespace caligo::host {

const calligraphic::CalligraphicProjector& DisplaySetup::require_projector() const {
  if (!projector) throw DisplaySetupError(source + " has no [calligraphic] table");
  return *projector;
}

calligraphic::DacModel DisplaySetup::dac_or_default() const {
  return dac ? *dac : calligraphic::default_dac_model();
}

DisplaySetup parse_display_setup(const std::string& toml_text, const std::string& source) {
  DisplaySetup s;
  s.source = source;
  try {
    s.profile = raster::parse_display(toml_text, source);
    s.projector = calligraphic::parse_projector(toml_text, source);
    s.dac = calligraphic::parse_dac_model(toml_text, source);
  } catch (const raster::DisplayError& e) {
    throw DisplaySetupError(e.what());
  } catch (const calligraphic::ProjectorError& e) {
    throw DisplaySetupError(e.what());
  }
  return s;
}

DisplaySetup load_display_setup(const std::string& path_or_default) {
  if (path_or_default == "default") {
    DisplaySetup s;
    s.source = "default";
    s.profile = raster::default_display();
    s.projector = calligraphic::default_projector();
    s.dac = calligraphic::default_dac_model();
    return s;
  }
  return parse_display_setup(
      toml_support::read_text_file<DisplaySetupError>(path_or_default, "display file"),
      path_or_default);
}

}  // namespace caligo::host
