#include "caligo/setup/frame_attributes.hpp"

#include <algorithm>
#include <memory>
#include <variant>

#include "caligo/core/time.hpp"
#include "caligo/raster/renderer.hpp"
#include "caligo/setup/settings.hpp"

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

Result load_background_exr(const std::string& path, const std::string& layer,
                           const raster::DisplayProfile& display, PipelineSetup& setup) {
  const auto n = static_cast<int>(setup.channels.size());
  const int w = display.width_px;
  const raster::ExrImage image = read_setting("--background-exr", path, raster::read_exr);
  if (std::find(image.channel_names.begin(), image.channel_names.end(), layer) ==
      image.channel_names.end()) {
    std::string have;
    for (const std::string& c : image.channel_names) have += (have.empty() ? "" : ", ") + c;
    throw setting_error("--background-layer",
                        path + " has no layer '" + layer + "' (it has " + have + ")");
  }
  const std::vector<float>& cd_m2 = image.channel(layer);
  setup.conditions.surface_images = read_setting("--background-exr", path, [&](const std::string&) {
    return std::make_shared<const std::vector<SurfaceImage>>(raster::surface_images_side_by_side(
        cd_m2, image.width, image.height, n, w, path + ":" + layer));
  });
  Result out = {{"path", path}, {"layer", layer}, {"width", image.width}, {"height", image.height}};
  // What the frame says of itself, where it is one of ours (its conditions' attributes).
  for (const raster::ExrNamedAttribute& a : image.attributes) {
    if (a.name.rfind("caligo.", 0) != 0) continue;
    if (const auto* d = std::get_if<double>(&a.value)) out["attributes"][a.name] = *d;
    if (const auto* t = std::get_if<std::string>(&a.value)) out["attributes"][a.name] = *t;
  }
  return out;
}

}  // namespace caligo::setup
