#pragma once

#include <vector>

#include <CLI/CLI.hpp>

#include "caligo/raster/display.hpp"
#include "caligo/raster/image_io.hpp"
#include "condition_args.hpp"

namespace caligo::cli {

// The conditions of a frame as OpenEXR header attributes (docs/image-formats.md).
std::vector<raster::ExrNamedAttribute> exr_condition_attributes(
    const PipelineSetup& setup, const raster::DisplayProfile& display);

// Registers `caligo render`: one frame of the raster path, every channel side by side, as 8-bit
// video (PNG) and optionally the scene-referred and display luminance (OpenEXR).
void add_render_command(CLI::App& app);

}  // namespace caligo::cli
