// A visual system's display file, read once: the raster profile (docs/display-format.md), the
// calligraphic projector of its [calligraphic] table when it has one, and the laser DAC of its
// [dac] table when it has one (docs/dac.md). Every command and every module that needs any of
// the three takes them from this one value, so a file is opened once per command.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

#include "caligo/calligraphic/dac.hpp"
#include "caligo/calligraphic/projector.hpp"
#include "caligo/raster/display.hpp"

namespace caligo::host {

// A display file that cannot be read, or one of its tables that is wrong (the message names the
// file, and the line and key where it has them), or a table a caller needs and the file lacks.
class DisplaySetupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DisplaySetup {
  std::string source;  // the file's path, or "default" for the embedded display
  raster::DisplayProfile profile;
  std::optional<calligraphic::CalligraphicProjector> projector;  // none: a raster-only display
  std::optional<calligraphic::DacModel> dac;                     // the [dac] table, if any

  // The projector; DisplaySetupError "<source> has no [calligraphic] table" without one.
  [[nodiscard]] const calligraphic::CalligraphicProjector& require_projector() const;
  // The laser DAC a DAC link or emulation drives: the [dac] table, or the default DAC
  // (calligraphic::default_dac_model) where the file has none.
  [[nodiscard]] calligraphic::DacModel dac_or_default() const;
};

// "default": the embedded display, projector and DAC; otherwise the file at that path, read once.
DisplaySetup load_display_setup(const std::string& path_or_default);
// The same from a display file's text already read (`source` names it in errors).
DisplaySetup parse_display_setup(const std::string& toml_text, const std::string& source);

}  // namespace caligo::host
