// The per-frame log line of `caligo run` and `caligo ig` (docs/command-line.md).
#include "frame_log.hpp"

#include <algorithm>
#include <string>

namespace caligo::cli {

Json frame_log_line(const host::LoopFrame& lf) {
  const host::HostFrame& f = *lf.frame;
  Json far = Json::object();
  for (int j = 0; j < kLightKindCount; ++j) {
    far[std::string(to_string(static_cast<LightKind>(j)))] =
        f.schedule.farthest_visible_m[static_cast<std::size_t>(j)];
  }
  double used = 0.0;
  for (const host::HostChannel& c : f.channels) used = std::max(used, c.field.used_s);
  return {
      {"frame", lf.number},
      {"t_s", lf.t_s},
      {"eye",
       {{"east_m", lf.eye.east_m},
        {"north_m", lf.eye.north_m},
        {"up_m", lf.eye.up_m},
        {"heading_deg", lf.eye.heading_deg},
        {"pitch_deg", lf.eye.pitch_deg}}},
      {"rvr_m", lf.conditions->rvr.value()},
      {"sigma_per_m", lf.conditions->extinction.sigma.value()},
      {"background_cd_m2", lf.conditions->background.value()},
      {"light_step", lf.conditions->light_steps.all},
      {"lights_drawn", {{"raster", f.raster_lights()}, {"calligraphic", f.calligraphic_lights()}}},
      {"shed", f.shed()},
      {"farthest_visible_m", far},
      {"field_time_used_s", used},
      {"stage_s",
       {{"schedule", f.stage_s.schedule},
        {"background", f.stage_s.background},
        {"field", f.stage_s.field},
        {"raster", f.stage_s.surfaces + f.stage_s.lights + f.stage_s.video},
        {"send", lf.send_s}}}};
}

}  // namespace caligo::cli
