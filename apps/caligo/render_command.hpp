#pragma once

#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

#include <CLI/CLI.hpp>

#include "caligo/raster/display.hpp"
#include "caligo/raster/image_io.hpp"
#include "condition_args.hpp"

namespace caligo::cli {

// Copies a channel's w × h rows into its place (column x0) in a side-by-side image dst_w wide.
template <class T>
void blit(std::span<const T> src, int w, int h, std::vector<T>& dst, int dst_w, int x0) {
  for (int y = 0; y < h; ++y) {
    std::copy_n(src.begin() + static_cast<std::ptrdiff_t>(y) * w, w,
                dst.begin() + static_cast<std::ptrdiff_t>(y) * dst_w + x0);
  }
}

// The conditions of a frame as OpenEXR header attributes (docs/image-formats.md).
std::vector<raster::ExrNamedAttribute> exr_condition_attributes(
    const PipelineSetup& setup, const raster::DisplayProfile& display);

// Registers `caligo render`: one frame of the raster path, every channel side by side, as 8-bit
// video (PNG) and optionally the scene-referred and display luminance (OpenEXR).
void add_render_command(CLI::App& app);

}  // namespace caligo::cli
