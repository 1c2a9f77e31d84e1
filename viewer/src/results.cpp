#include "caligo/viewer/results.hpp"

#include <string>

#include "caligo/emulator/results.hpp"

namespace caligo::viewer {

Result overlay_result(const Overlay& o) {
  Result j;
  j["t_s"] = o.t_s;
  j["mode"] = std::string(emulator::to_string(o.mode));
  j["rvr_set_m"] = o.rvr_set_m;
  j["rvr_seen_m"] = o.rvr_seen_m;
  j["farthest_seen_m"] = farthest_result(o.farthest_seen_m);
  j["lights_drawn"] = o.lights_drawn;
  j["lights_seen"] = o.lights_seen;
  j["raster_lights"] = o.raster_lights;
  j["calligraphic_lights"] = o.calligraphic_lights;
  j["emulate_s"] = o.emulate_s;
  return j;
}

Result pick_result(const Pick& p) {
  Result j;
  j["found"] = p.found;
  j["channel"] = p.channel;
  j["x_px"] = p.x_px;
  j["y_px"] = p.y_px;
  if (!p.found) return j;
  const emulator::LightMeasurement& m = p.light;
  j["id"] = m.id;
  j["kind"] = std::string(to_string(m.kind));
  j["path"] = std::string(to_string(m.path));
  j["distance_m"] = m.range_m;
  j["illuminance_lx"] = p.illuminance_lx;
  j["visibility"] = m.visibility;
  j["delivered_lx"] = m.delivered_lx;
  j["background_cd_m2"] = m.background_cd_m2;
  j["display_visibility"] = m.display_visibility;
  j["seen"] = m.seen;
  j["resolved"] = m.resolved;
  j["sigma_px"] = p.sigma_px;
  j["radius_px"] = p.radius_px;
  j["fwhm_arcmin"] = p.fwhm_arcmin;
  if (m.path == DisplayPath::calligraphic) j["dwell_s"] = p.dwell_s;
  j["offset_px"] = p.distance_px;
  return j;
}

Result event_result(const ViewerEvent& e) {
  Result j;
  j["t_s"] = e.t_s;
  j["line"] = e.line;
  j["action"] = std::string(to_string(e.kind));
  if (e.pick) j["pick"] = pick_result(*e.pick);
  if (!e.path.empty() && e.width_px > 0) {
    j["screenshot"] = e.path;
    j["width_px"] = e.width_px;
    j["height_px"] = e.height_px;
  }
  if (!e.error.empty()) j["error"] = e.error;
  if (!e.path.empty() && e.width_px == 0 && e.verification == nullptr) j["file"] = e.path;
  if (e.verification != nullptr) j["lights"] = e.path;
  j["overlay"] = overlay_result(e.overlay);
  return j;
}

}  // namespace caligo::viewer
