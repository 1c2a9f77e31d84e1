// An emulated frame as files (docs/image-formats.md): the composite in cd/m² at the eye as
// OpenEXR (composite.X, composite.Y, composite.Z and the frame without its lights, dark.Y; every
// channel side by side) and its preview as an 8-bit RGB PNG — what `caligo emulate` and
// `caligo demo` write.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "caligo/emulator/emulator.hpp"
#include "caligo/raster/display.hpp"
#include "caligo/raster/image_io.hpp"

namespace caligo::emulator {

// The preview: each channel's composite through the display's own inverse EOTF, clamped at its
// peak (the beam's spots, far above the raster peak, show white), channels side by side.
std::vector<std::uint8_t> preview_rgb8(const EmulatedFrame& frame,
                                       const raster::DisplayProfile& display);

// Writes the composite to `exr` (when not empty) with `attributes` and the frame's mode and
// channel count, and the preview to `png` (when not empty); raster::ImageError when either
// cannot be written.
void write_emulated_frame(const EmulatedFrame& frame, const raster::DisplayProfile& display,
                          std::vector<raster::ExrNamedAttribute> attributes, const std::string& exr,
                          const std::string& png);

}  // namespace caligo::emulator
