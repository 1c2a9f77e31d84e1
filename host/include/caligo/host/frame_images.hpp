// A host frame's channels side by side (raster/side_by_side.hpp) as the files caligo writes of
// it (docs/image-formats.md): the 8-bit RGB video (`render --out`, `run --video-dir`) and, when
// asked, the HDR layers `render --exr` writes — scene.Y (scene-referred cd/m²), display.Y and
// display.R/G/B (what the display shows, cd/m² and its channels' linear values). And the frame's
// result in the keys `render --json` prints.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "caligo/calligraphic/ilda.hpp"
#include "caligo/calligraphic/projector.hpp"
#include "caligo/core/result.hpp"
#include "caligo/host/hybrid_host.hpp"
#include "caligo/raster/display.hpp"
#include "caligo/raster/image_io.hpp"

namespace caligo::host {

struct FrameImages {
  int width = 0, height = 0;              // every channel side by side
  std::vector<std::uint8_t> video;        // RGB, 3 bytes a pixel
  std::vector<float> scene_y, display_y;  // with the HDR layers only
  std::array<std::vector<float>, 3> display_rgb;
  // The HDR layers as OpenEXR layers (views of this object's vectors).
  [[nodiscard]] std::vector<raster::ExrLayer> exr_layers() const;
};

// The frame's video (every channel with raster video) and, with `hdr_layers`, its HDR layers.
FrameImages frame_images(const HostFrame& frame, const raster::DisplayProfile& display,
                         bool hdr_layers);

// `run --video-dir`: the frame's video as DIR/frame_NNNNNN.png (`number` six digits);
// raster::ImageError naming the file when it cannot be written. Returns the path.
std::string write_video_png(const std::string& dir, long long number, const HostFrame& frame,
                            const raster::DisplayProfile& display);

// What `render --json` says of a frame before its file names and timings: width, height,
// channel_count, display, display_peak_cd_m2, peak_cd_m2, background_cd_m2, raster_lights,
// clipped_lights, calligraphic_lights, shed_to_raster, video_out_of_range_values; and each
// channel's (name, raster_lights, clipped_lights, calligraphic_lights, shed_to_raster,
// peak_cd_m2) in `channels` (put at the end by the caller).
struct FrameSummary {
  Result result;
  Result channels = Result::array();
  double display_background_cd_m2 = 0.0;  // the last channel's displayed background
};
FrameSummary frame_summary(const HostFrame& frame, const raster::DisplayProfile& display,
                           const std::vector<Channel>& channels);

// What `calligraphic --json` says of a frame's fields: the projector's name, the points, shed and
// clipped lights of every channel, the busiest field's time (used, slew, dwell, settle) against
// the budget, the code range, the scheduler's calligraphic count, and each channel's field
// (calligraphic::field_result) in `channels`.
Result frame_fields_result(const HostFrame& frame, const std::vector<Channel>& channels,
                           const calligraphic::CalligraphicProjector& projector);

// The frame's fields as ILDA format-5 frames, one a channel ("ch 1", "ch 2", ...).
std::vector<calligraphic::IldaFrame> frame_ilda(const HostFrame& frame);

}  // namespace caligo::host
