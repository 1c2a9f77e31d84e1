// Floating-point dither from display luminance to 8-bit drive codes.
//
// Each pixel's target luminance L (cd/m²) lies between the light of two neighbouring codes,
// L(lo) <= L < L(hi) through the display's EOTF. The pixel shows hi with probability
// p = (L - L(lo)) / (L(hi) - L(lo)), so that the expected emitted light is exactly L: unbiased in
// linear light at every code, the darkest included, where a dither in code space would be
// visibly biased. In code space the mean stays within f(1 - f)(γ - 1)/(2 lo) of the float code,
// under 0.02 LSB from code 8 up for γ = 2.2.
//
// The choice compares p with a threshold mask: a 16 × 16 blue-noise tile (void-and-cluster,
// Ulichney 1993) refined across a 64 × 64 torus by a 4 × 4 ordered offset, so that every 16 × 16
// window holds each of the tile's 256 levels once; its values step along the golden-ratio
// sequence frame by frame, so that each pixel's thresholds spread evenly over time as well.
// Deterministic: the output depends only on the input and the frame number.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "caligo/raster/display.hpp"

namespace caligo::raster {

inline constexpr int kBlueNoiseSize = 64;

// The mask's thresholds in (0, 1): each of the 4096 values (k + 0.5)/4096 exactly once.
const std::array<float, kBlueNoiseSize * kBlueNoiseSize>& blue_noise_mask();

// The threshold of pixel (x, y) in frame `frame`.
float dither_threshold(int x, int y, std::uint64_t frame);

// Luminance (cd/m², row-major, width × height) to 8-bit codes for `eotf`. NaN and negative
// luminance show as black, above-peak as code 255; the count of such pixels is returned.
std::size_t dither_to_8bit(std::span<const float> luminance_cd_m2, int width, int height,
                           const Eotf& eotf, std::uint64_t frame, std::span<std::uint8_t> out);

// The instruction sets the dither has rows for. Every kernel gives the same bytes (the same
// search result and the same single-precision operations); `automatic` takes the widest this
// CPU has. The others are for tests and benchmarks: asking for one the CPU lacks throws
// std::invalid_argument.
enum class DitherKernel { automatic, portable, avx2, avx512 };
bool dither_kernel_available(DitherKernel kernel);
std::size_t dither_to_8bit(std::span<const float> luminance_cd_m2, int width, int height,
                           const Eotf& eotf, std::uint64_t frame, std::span<std::uint8_t> out,
                           DitherKernel kernel);

}  // namespace caligo::raster
