// A frame's conditions as OpenEXR header attributes (`caligo.scene`, `caligo.rvr_m`, ...:
// docs/image-formats.md), written by every command that writes a frame, read back by
// `render --background-exr`.
#pragma once

#include <vector>

#include "caligo/raster/display.hpp"
#include "caligo/raster/image_io.hpp"
#include "caligo/setup/pipeline_setup.hpp"

namespace caligo::setup {

std::vector<raster::ExrNamedAttribute> exr_condition_attributes(
    const PipelineSetup& setup, const raster::DisplayProfile& display);

}  // namespace caligo::setup
