#pragma once

#include <CLI/CLI.hpp>

namespace caligo::cli {

// Registers `caligo render`: one frame of the raster path, every channel side by side, as 8-bit
// video (PNG) and optionally the scene-referred and display luminance (OpenEXR).
void add_render_command(CLI::App& app);

}  // namespace caligo::cli
