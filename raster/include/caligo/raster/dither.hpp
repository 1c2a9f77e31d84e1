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
#include <memory>
#include <span>
#include <vector>

#include "caligo/raster/display.hpp"
#include "caligo/raster/framebuffer.hpp"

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

// The dither of one EOTF in one frame, a row at a time (the tables made once): what
// dither_to_8bit does for each row, for a caller that makes its rows itself (the colour video).
class RowDitherer {
 public:
  RowDitherer(const Eotf& eotf, std::uint64_t frame, int width,
              DitherKernel kernel = DitherKernel::automatic);
  ~RowDitherer();
  RowDitherer(const RowDitherer&) = delete;
  RowDitherer& operator=(const RowDitherer&) = delete;
  // `width` values of row `y` (whose thresholds it takes) to codes; returns the pixels clamped.
  // `stream` (0..2) keeps the kernel's choice of path per sequence of rows (a frame's red, green
  // and blue rows are three such sequences, each with its own texture); the codes do not depend
  // on it.
  std::size_t row(const float* in, std::uint8_t* out, int y, int stream = 0);
  // The part [x0, x0 + n) of row y (x0 a multiple of kBlueNoiseSize, x0 + n <= width): the same
  // codes `row` gives those pixels. `in` and `out` point at the part's first pixel.
  std::size_t row_part(const float* in, std::uint8_t* out, int y, int x0, int n, int stream = 0);

 private:
  struct Tables;
  std::unique_ptr<Tables> t_;
  int width_;
};
std::size_t dither_to_8bit(std::span<const float> luminance_cd_m2, int width, int height,
                           const Eotf& eotf, std::uint64_t frame, std::span<std::uint8_t> out,
                           DitherKernel kernel);

// How a frame's XYZ (luminance Y, chroma ΔX and ΔZ over the D65 white: framebuffer.hpp) becomes
// a display's channel values, v_c = Y w_c + a_c ΔX + b_c ΔZ: w the display's channels of D65 at
// Y = 1 (exactly 1, 1, 1 on a D65 display, so a neutral pixel's channels are its luminance), a and
// b the X and Z columns of the display's XYZ → RGB matrix (single precision).
struct VideoColourMap {
  std::array<float, 3> white{1.0f, 1.0f, 1.0f}, from_x{}, from_z{};
  bool neutral_is_grey = true;  // w = (1, 1, 1)
  static VideoColourMap of(const ColourSpace& space);
};

// Row y of channel `channel` (0 red, 1 green, 2 blue)'s linear values, in the units of the
// display's EOTF (cd/m² of the white those values would make on all three): width() floats.
void channel_row(const HdrFrame& frame, const VideoColourMap& map, int channel, int y, float* out);

// A preview of a frame on a display: each channel's drive through its inverse EOTF, rounded and
// clamped to the display's range (no dither); 3 bytes a pixel, row-major from the top-left.
std::vector<std::uint8_t> preview_rgb8(const HdrFrame& frame, const DisplayProfile& display);

// The preview's code of one value: round(255 drive(v)), half away from zero; a value that is
// not finite shows as 0 cd/m².
std::uint8_t preview_code(const Eotf& eotf, float value);
// The same codes without the inverse EOTF's power per value: each code's smallest float, found
// once, and a search among them (the same code for every float; 255 bisections to make).
class PreviewCodes {
 public:
  explicit PreviewCodes(const Eotf& eotf);
  std::uint8_t operator()(float value) const;
  // n values' codes to out[0], out[stride], ..: the same codes, 16 at a compare with AVX-512.
  void row(const float* in, std::uint8_t* out, std::size_t n, std::size_t stride) const;

 private:
  std::array<float, 256> first_{};  // the smallest float of each code (+inf: none reaches it)
};

// The display frame to 8-bit RGB video (3 bytes a pixel, row-major from the top-left): each
// channel's value dithered through that channel's EOTF with the pixel's one threshold, so a
// neutral pixel on a D65 display gives R = G = B, the code dither_to_8bit gives its luminance.
// Colours come in gamut (the renderer maps each light's colour into the display's gamut), a
// channel above its peak or below black is clamped like a luminance; returns the channel values
// clamped.
std::size_t dither_to_rgb8(const HdrFrame& frame, const DisplayProfile& display,
                           std::uint64_t frame_number, std::span<std::uint8_t> out,
                           DitherKernel kernel = DitherKernel::automatic);

}  // namespace caligo::raster
