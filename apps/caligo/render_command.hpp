#pragma once

#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

#include <CLI/CLI.hpp>

#include "caligo/raster/display.hpp"
#include "caligo/raster/image_io.hpp"
#include "caligo/raster/side_by_side.hpp"
#include "caligo/setup/frame_attributes.hpp"
#include "condition_args.hpp"

namespace caligo::cli {

using setup::exr_condition_attributes;

// Registers `caligo render`: one frame of the raster path, every channel side by side, as 8-bit
// video (PNG) and optionally the scene-referred and display luminance (OpenEXR).
void add_render_command(CLI::App& app);

}  // namespace caligo::cli
