#include "caligo/host/frame_images.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "caligo/calligraphic/results.hpp"
#include "caligo/raster/dither.hpp"
#include "caligo/raster/side_by_side.hpp"

namespace caligo::host {

std::vector<raster::ExrLayer> FrameImages::exr_layers() const {
  return {{"scene.Y", scene_y},
          {"display.Y", display_y},
          {"display.R", display_rgb[0]},
          {"display.G", display_rgb[1]},
          {"display.B", display_rgb[2]}};
}

FrameImages frame_images(const HostFrame& frame, const raster::DisplayProfile& display,
                         bool hdr_layers) {
  const int w = display.width_px, h = display.height_px;
  const auto n = static_cast<int>(frame.channels.size());
  FrameImages out;
  out.width = w * n, out.height = h;
  const std::size_t pixels = static_cast<std::size_t>(out.width) * h;
  out.video.resize(3 * pixels);
  if (hdr_layers) {
    out.scene_y.resize(pixels), out.display_y.resize(pixels);
    for (auto& c : out.display_rgb) c.resize(pixels);
  }
  const raster::VideoColourMap colour_map = raster::VideoColourMap::of(display.colour_space());
  std::vector<float> row(static_cast<std::size_t>(w));
  for (int k = 0; k < n; ++k) {
    const raster::ChannelFrame& f = *frame.channels[static_cast<std::size_t>(k)].raster;
    raster::blit<std::uint8_t>(f.video, 3 * w, h, out.video, 3 * out.width, 3 * k * w);
    if (!hdr_layers) continue;
    raster::blit<float>(f.scene.luminance(), w, h, out.scene_y, out.width, k * w);
    raster::blit<float>(f.display.luminance(), w, h, out.display_y, out.width, k * w);
    for (int c = 0; c < 3; ++c) {
      for (int y = 0; y < h; ++y) {
        raster::channel_row(f.display, colour_map, c, y, row.data());
        std::copy(row.begin(), row.end(),
                  out.display_rgb[static_cast<std::size_t>(c)].begin() +
                      static_cast<std::ptrdiff_t>(static_cast<std::size_t>(y) * out.width +
                                                  static_cast<std::size_t>(k * w)));
      }
    }
  }
  return out;
}

FrameSummary frame_summary(const HostFrame& frame, const raster::DisplayProfile& display,
                           const std::vector<Channel>& channels) {
  FrameSummary s;
  int raster_lights = 0, clipped = 0;
  std::size_t out_of_range = 0;
  double peak = 0.0;
  for (std::size_t k = 0; k < frame.channels.size(); ++k) {
    const HostChannel& hc = frame.channels[k];
    const raster::ChannelFrame& f = *hc.raster;
    raster_lights += f.raster_lights, clipped += f.clipped_lights;
    out_of_range += f.video_out_of_range;
    s.display_background_cd_m2 = f.display_background.value();
    const auto lum = f.display.luminance();
    const double channel_peak = *std::max_element(lum.begin(), lum.end());
    peak = std::max(peak, channel_peak);
    s.channels.push_back({{"name", channels[k].name},
                          {"raster_lights", f.raster_lights},
                          {"clipped_lights", f.clipped_lights},
                          {"calligraphic_lights", hc.field.points.size()},
                          {"shed_to_raster", hc.field.shed_to_raster.size()},
                          {"peak_cd_m2", channel_peak}});
  }
  Result& out = s.result;
  out["width"] = display.width_px * static_cast<int>(frame.channels.size());
  out["height"] = display.height_px;
  out["channel_count"] = frame.channels.size();
  out["display"] = display.name;
  out["display_peak_cd_m2"] = display.eotf.peak().value();
  out["peak_cd_m2"] = peak;
  out["background_cd_m2"] = s.display_background_cd_m2;
  out["raster_lights"] = raster_lights;
  out["clipped_lights"] = clipped;
  out["calligraphic_lights"] = frame.calligraphic_lights();
  out["shed_to_raster"] = frame.shed();
  out["video_out_of_range_values"] = out_of_range;
  return s;
}

Result frame_fields_result(const HostFrame& frame, const std::vector<Channel>& channels,
                           const calligraphic::CalligraphicProjector& projector) {
  Result per_channel = Result::array();
  std::size_t points = 0, shed = 0;
  int clipped = 0;
  std::uint16_t min_code = 0xffff, max_code = 0;
  const calligraphic::Field* busiest = nullptr;
  for (std::size_t k = 0; k < frame.channels.size() && k < channels.size(); ++k) {
    const calligraphic::Field& f = frame.channels[k].field;
    points += f.points.size(), shed += f.shed_to_raster.size(), clipped += f.clipped;
    if (busiest == nullptr || f.used_s > busiest->used_s) busiest = &f;
    if (!f.points.empty()) {
      min_code = std::min(min_code, f.min_code), max_code = std::max(max_code, f.max_code);
    }
    per_channel.push_back(calligraphic::field_result(channels[k].name, f, projector));
  }
  if (points == 0) min_code = 0;
  Result out;
  out["display"] = projector.name;
  out["points"] = points;
  out["shed_to_raster"] = shed;
  out["clipped"] = clipped;
  out["budget_s"] = projector.field_budget_s;
  out["used_s"] = busiest ? busiest->used_s : 0.0;
  out["slew_s"] = busiest ? busiest->slew_s : 0.0;
  out["dwell_s"] = busiest ? busiest->dwell_s : 0.0;
  out["settle_s"] = busiest ? busiest->settle_s : 0.0;
  out["max_code"] = max_code;
  out["min_code"] = min_code;
  out["scheduled_calligraphic"] = frame.schedule.counts.calligraphic;
  out["channels"] = per_channel;
  return out;
}

std::vector<calligraphic::IldaFrame> frame_ilda(const HostFrame& frame) {
  std::vector<calligraphic::IldaFrame> frames;
  const auto n = static_cast<std::uint16_t>(frame.channels.size());
  for (std::uint16_t k = 0; k < n; ++k) {
    frames.push_back(
        calligraphic::field_to_ilda(frame.channels[k].field, "ch " + std::to_string(k + 1), k, n));
  }
  return frames;
}

std::string write_video_png(const std::string& dir, long long number, const HostFrame& frame,
                            const raster::DisplayProfile& display) {
  const FrameImages images = frame_images(frame, display, false);
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06lld.png", number);
  const std::string path = (std::filesystem::path(dir) / name).string();
  raster::write_png_rgb8(path, images.width, images.height, images.video);
  return path;
}

}  // namespace caligo::host
