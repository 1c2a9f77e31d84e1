#include "caligo/core/schedule_results.hpp"

#include <algorithm>
#include <string>
#include <vector>

namespace caligo {

Result farthest_result(const std::array<double, kLightKindCount>& farthest_m) {
  Result far = Result::object();
  for (int k = 0; k < kLightKindCount; ++k) {
    far[std::string(to_string(static_cast<LightKind>(k)))] =
        farthest_m[static_cast<std::size_t>(k)];
  }
  return far;
}

Result scheduled_light_result(const ScheduledLight& l) {
  Result j;
  j["id"] = l.id;
  j["kind"] = std::string(to_string(l.kind));
  j["range_m"] = l.range_m;
  j["intensity_cd"] = l.intensity_cd;
  j["illuminance_lx"] = l.illuminance_lx;
  j["visibility_ratio"] = l.visibility_ratio;
  j["screen_x"] = l.screen_x_px;
  j["screen_y"] = l.screen_y_px;
  j["angular_size_arcmin"] = l.angular_size_arcmin;
  j["path"] = std::string(to_string(l.path));
  j["channel"] = l.channel;
  return j;
}

Result schedule_result(const FrameSchedule& frame, std::span<const Channel> channels,
                       double draw_visibility_ratio) {
  Result out;
  out["lights_total"] = frame.counts.lights_total;
  out["lights_in_view"] = frame.counts.in_view;
  out["visible"] = frame.counts.visible;
  out["raster"] = frame.counts.raster;
  out["calligraphic"] = frame.counts.calligraphic;
  out["culled"] = frame.counts.culled;
  out["shed_to_raster"] = frame.counts.shed_to_raster;
  out["flash_off"] = frame.counts.flash_off;
  out["evaluated"] = frame.counts.evaluated;
  out["cull_radius_m"] = frame.cull_radius_m;
  out["draw_visibility_ratio"] = draw_visibility_ratio;
  out["farthest_visible_m"] = farthest_result(frame.farthest_visible_m);
  Result per_channel = Result::array();
  for (std::size_t c = 0; c < frame.channels.size() && c < channels.size(); ++c) {
    const ChannelLights& l = frame.channels[c];
    per_channel.push_back({{"name", channels[c].name},
                           {"raster", l.raster.size()},
                           {"calligraphic", l.calligraphic.size()},
                           {"shed_to_raster", l.shed_to_raster},
                           {"calligraphic_estimated_s", l.calligraphic_estimated_s},
                           {"calligraphic_budget_s", channels[c].calligraphic_budget_s}});
  }
  out["channels"] = per_channel;
  return out;
}

Result scheduled_lights_result(const FrameSchedule& frame) {
  std::vector<ScheduledLight> all;
  for (const ChannelLights& c : frame.channels) {
    all.insert(all.end(), c.raster.begin(), c.raster.end());
    all.insert(all.end(), c.calligraphic.begin(), c.calligraphic.end());
  }
  std::sort(all.begin(), all.end(),
            [](const ScheduledLight& a, const ScheduledLight& b) { return a.id < b.id; });
  Result lights = Result::array();
  for (const ScheduledLight& l : all) lights.push_back(scheduled_light_result(l));
  return lights;
}

}  // namespace caligo
