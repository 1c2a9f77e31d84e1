// The raster path on the GPU: a channel's surfaces and fog, its raster lights' splats, the
// display's tone map, toe and calibration, and the dither to 8-bit video, in OpenGL 3.3 (GLSL
// 330; the shaders are installed in share/caligo/shaders/ for an image generator to take).
//
// The CPU path (raster/renderer.hpp) is the reference. Per frame the GPU is given what the CPU
// path decides per light — the host's splats: each raster light's position, profile and target,
// the footprint's single-precision increments (raster::splat_footprint) — and does the work per
// pixel:
//   1. surfaces.frag: n × n rays a pixel, ground, runway halves and markings, Koschmieder's fog
//      with airlight; the display frame toe(s L, black) into a 32-bit float target;
//   2. splat.vert/.frag: one instanced quad a light over its footprint, the CPU's increments
//      added by blending in the lights' order;
//   3. video.frag: the EOTF's code lights and this field's blue-noise thresholds, the unbiased
//      float dither (raster/dither.hpp) into an 8-bit integer target, read back.
// Single precision on the GPU where the CPU shades in double: the video matches the CPU's to
// within a code at a few pixels in ten thousand (tests/viewer, docs/viewer.md).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "caligo/core/view.hpp"
#include "caligo/emulator/emulator.hpp"
#include "caligo/raster/renderer.hpp"

namespace caligo::viewer {

struct GpuTimes {
  // The last frame's passes (wall clock, each waited for); video_s includes the read-back.
  double surfaces_s = 0.0, splats_s = 0.0, video_s = 0.0;
};

// Why the GPU path refuses fog with height (its surfaces shader has one σ).
inline constexpr const char* kLayeredFogRefused =
    "view: the GPU raster path shades one extinction everywhere; fog with height (--fog-top) is "
    "drawn by the CPU path (caligo render, emulate, check, qtg)";

class GpuRasterPath final : public emulator::RasterVideoSource {
 public:
  // Needs a current OpenGL 3.3 core context (GlWindow) for its whole life. `renderer` is the
  // CPU path this one follows (its display, tone map, samples and surfaces) and must outlive it;
  // `channels` are the channels it renders (the renderer's display geometry). ViewerError when a
  // shader does not build, or the surfaces have verification targets (not on the GPU path).
  GpuRasterPath(const raster::RasterRenderer& renderer, std::vector<Channel> channels);
  ~GpuRasterPath() override;
  GpuRasterPath(const GpuRasterPath&) = delete;
  GpuRasterPath& operator=(const GpuRasterPath&) = delete;

  // RasterVideoSource: passes 1–3 for `channel` (1 and 2 only when the eye, conditions or splats
  // changed since its last frame).
  void render(std::size_t channel, const EyePoint& eye, const raster::RasterConditions& conditions,
              std::span<const raster::RasterSplat> splats, std::uint64_t field,
              std::span<std::uint8_t> video) override;

  // Passes 1 and 2 alone, and pass 3 of the frame they left (for benchmarks and tests).
  void draw_display(std::size_t channel, const EyePoint& eye,
                    const raster::RasterConditions& conditions,
                    std::span<const raster::RasterSplat> splats);
  void video(std::size_t channel, std::uint64_t field, std::span<std::uint8_t> out);
  // The display frame (cd/m², rows from the top) the last draw_display left.
  [[nodiscard]] std::vector<float> display_frame(std::size_t channel) const;

  [[nodiscard]] const GpuTimes& times() const { return times_; }
  [[nodiscard]] const std::vector<Channel>& channels() const { return channels_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<Channel> channels_;
  GpuTimes times_;
};

}  // namespace caligo::viewer
