// A frame's conditions as OpenEXR header attributes (`caligo.scene`, `caligo.rvr_m`, ...:
// docs/image-formats.md), written by every command that writes a frame, read back by
// `render --background-exr`, which takes an image generator's frame as the surfaces.
#pragma once

#include <string>
#include <vector>

#include "caligo/raster/display.hpp"
#include "caligo/raster/image_io.hpp"
#include "caligo/setup/pipeline_setup.hpp"

namespace caligo::setup {

std::vector<raster::ExrNamedAttribute> exr_condition_attributes(
    const PipelineSetup& setup, const raster::DisplayProfile& display);

// An image generator's frame as each channel's surfaces (`render --background-exr`, the layer
// `layer` of scene-linear cd/m², every channel of `display` side by side as `render --exr`
// writes scene.Y), put into `setup.conditions.surface_images`. Returns what the result reports of
// it: path, layer, size and its `caligo.*` attributes. SettingError naming --background-exr or
// --background-layer.
Result load_background_exr(const std::string& path, const std::string& layer,
                           const raster::DisplayProfile& display, PipelineSetup& setup);

}  // namespace caligo::setup
