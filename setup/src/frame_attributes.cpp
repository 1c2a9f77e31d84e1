#include "caligo/setup/frame_attributes.hpp"

#include "caligo/core/time.hpp"

namespace caligo::setup {

std::vector<raster::ExrNamedAttribute> exr_condition_attributes(
    const PipelineSetup& setup, const raster::DisplayProfile& display) {
  const Conditions& c = setup.conditions;
  return {{"caligo.scene", setup.scene.name},
          {"caligo.rvr_m", c.rvr.value()},
          {"caligo.sigma_per_m", c.extinction.sigma.value()},
          {"caligo.mor_m", c.extinction.mor.value()},
          {"caligo.governing", std::string(to_string(c.extinction.governing))},
          {"caligo.background_cd_m2", c.background.value()},
          {"caligo.ambient_lx", c.ambient_illuminance().value()},
          {"caligo.threshold_model", std::string(setup.threshold->name())},
          {"caligo.light_step", static_cast<double>(c.light_steps.all)},
          {"caligo.time", c.sky ? format_iso8601(c.sky->time) : std::string("none")},
          {"caligo.display", display.name},
          {"caligo.display_peak_cd_m2", display.eotf.peak().value()},
          {"caligo.display_black_cd_m2", display.eotf.black().value()}};
}

}  // namespace caligo::setup
