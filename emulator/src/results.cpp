#include "caligo/emulator/results.hpp"

#include "caligo/core/schedule_results.hpp"

#include <algorithm>

namespace caligo::emulator {
namespace {

// A drawn or measured light's identity, place and intent: the keys emulate --json and
// check --json share (DrawnLight and LightMeasurement name them alike).
template <class Light>
Result light_result(const Light& l, double intended_display_visibility) {
  return {{"id", l.id},
          {"kind", std::string(to_string(l.kind))},
          {"path", std::string(to_string(l.path))},
          {"channel", l.channel},
          {"range_m", l.range_m},
          {"x_px", l.x_px},
          {"y_px", l.y_px},
          {"visibility", l.visibility},
          {"intended_lx", l.target_lx},
          {"intended_display_visibility", intended_display_visibility},
          {"clipped", l.clipped},
          {"cut", l.cut}};
}

}  // namespace

// Every light a frame drew, with what its path meant to deliver (emulate --json; check --json
// adds what was measured).
Result drawn_lights_result(const EmulatedFrame& f, const ThresholdModel& threshold) {
  Result lights = Result::array();
  for (const ChannelEmulation& c : f.channels) {
    for (const DrawnLight& l : c.lights) {
      const double e_t = threshold.threshold(CandelaPerM2(l.background_cd_m2)).value();
      Result j = light_result(l, e_t > 0.0 ? l.target_lx / e_t : 0.0);
      j["background_cd_m2"] = l.background_cd_m2;  // the displayed background it was drawn on
      lights.push_back(std::move(j));
    }
  }
  return lights;
}

Result emulation_result(const EmulatedFrame& f) {
  int raster = 0, beam = 0, shed = 0, clipped_r = 0, clipped_c = 0;
  double used = 0.0, budget = 0.0, peak = 0.0;
  double raster_s = 0.0, field_s = 0.0, firmware_s = 0.0, emulate_s = 0.0;
  bool overrun = false;
  Result channels = Result::array();
  for (const ChannelEmulation& c : f.channels) {
    raster += c.raster_lights, beam += c.calligraphic_lights, shed += c.shed_to_raster;
    clipped_r += c.clipped_raster, clipped_c += c.clipped_calligraphic;
    overrun = overrun || c.beam.overrun;
    used = std::max(used, c.beam.used_s), budget = c.beam.budget_s;
    raster_s += c.raster_s, field_s += c.field_s, firmware_s += c.firmware_s,
        emulate_s += c.emulate_s;
    const auto lum = c.composite.luminance();
    const double channel_peak = lum.empty() ? 0.0 : *std::max_element(lum.begin(), lum.end());
    peak = std::max(peak, channel_peak);
    channels.push_back({{"raster_lights", c.raster_lights},
                        {"calligraphic_lights", c.calligraphic_lights},
                        {"shed_to_raster", c.shed_to_raster},
                        {"beam_used_s", c.beam.used_s},
                        {"beam_energy_lx", c.beam.energy_lx},
                        {"firmware_list", c.firmware_list},
                        {"peak_cd_m2", channel_peak}});
  }
  Result out;
  out["mode"] = std::string(to_string(f.mode));
  out["raster_lights"] = raster;
  out["calligraphic_lights"] = beam;
  out["shed_to_raster"] = shed;
  out["clipped_raster"] = clipped_r;
  out["clipped_calligraphic"] = clipped_c;
  out["beam_budget_s"] = budget;
  out["beam_used_s"] = used;
  out["beam_overrun"] = overrun;
  out["peak_cd_m2"] = peak;
  out["stage_s"] = {{"schedule", f.schedule_s},
                    {"raster", raster_s},
                    {"display_list", field_s},
                    {"firmware", firmware_s},
                    {"emulate", emulate_s}};
  out["channels"] = channels;
  return out;
}

Result verification_result(const Verification& v) {
  Result modes;
  for (std::size_t i = 0; i < v.modes.size(); ++i) {
    const ModeVerification& m = v.modes[i];
    modes[std::string(to_string(m.mode))] = {
        {"farthest_visible_m", farthest_result(m.farthest_seen_m)},
        {"rvr_seen_m", m.rvr_seen_m},
        {"lights_drawn", m.lights_drawn},
        {"lights_seen", m.lights_seen},
        {"lights_unresolved", m.lights_unresolved},
        {"lights_cut", m.lights_cut},
        {"raster_lights", m.raster_lights},
        {"calligraphic_lights", m.calligraphic_lights},
        {"beam_used_s", m.beam_used_s},
        {"beam_budget_s", m.beam_budget_s},
        {"max_energy_error", i == 2   ? v.mixed_max_energy_error
                             : i == 3 ? v.split_max_energy_error
                                      : v.max_energy_error},
        {"pass", v.rvr_pass[i] && !m.beam_overrun && v.energy_pass && v.beam_fell_short == 0 &&
                     v.colour_pass}};
  }
  Result out;
  out["rvr_set_m"] = v.rvr_set_m;
  out["lights_govern"] = v.lights_govern;
  out["edge_spacing_m"] = v.edge_spacing_m;
  out["modes"] = modes;
  out["lights_compared"] = v.compared;
  out["max_energy_error"] = v.max_energy_error;
  out["mixed_max_energy_error"] = v.mixed_max_energy_error;
  out["split_max_energy_error"] = v.split_max_energy_error;
  out["above_raster_ceiling"] = v.above_raster_ceiling;
  out["beam_fell_short"] = v.beam_fell_short;
  out["beam_keeps_rising"] = v.beam_keeps_rising;
  out["positions"] = {{"spots_located", v.spots_located},
                      {"max_error_px", v.max_position_error_px},
                      {"pass", v.position_pass}};
  out["colour"] = {{"lights_checked", v.colour_checked},
                   {"max_error_uv", v.colour_max_error_uv},
                   {"lights_checked_in_gamut", v.colour_checked_in_gamut},
                   {"specified_max_error_uv", v.colour_specified_max_error_uv},
                   {"paths_compared", v.colour_paths_compared},
                   {"paths_max_error_uv", v.colour_paths_max_error_uv},
                   {"pass", v.colour_pass}};
  out["pass"] = v.pass;
  return out;
}

Result measurements_result(const ModeVerification& m) {
  Result lights = Result::array();
  for (const LightMeasurement& l : m.lights) {
    Result j = light_result(l, l.intended_display_visibility);
    j["delivered_lx"] = l.delivered_lx;
    j["background_cd_m2"] = l.background_cd_m2;  // as measured
    j["display_threshold_lx"] = l.display_threshold_lx;
    j["display_visibility"] = l.display_visibility;
    j["resolved"] = l.resolved;
    j["seen"] = l.seen;
    if (l.colour_measured) j["measured_xy"] = {l.measured_colour.x, l.measured_colour.y};
    if (l.located) {
      j["located_px"] = {l.located_x_px, l.located_y_px};
      j["position_error_px"] = l.position_error_px;
    }
    lights.push_back(std::move(j));
  }
  return lights;
}

Result vgs_result(const VgsResult& r) {
  Result out;
  out["vgs_near_m"] = r.segment.near_ahead_m;
  out["vgs_far_m"] = r.segment.far_ahead_m;
  out["vgs_length_m"] = r.segment.length_m();
  out["vgs_near_from_threshold_m"] = r.segment.near_along_m;
  out["vgs_far_from_threshold_m"] = r.segment.far_along_m;
  out["far_slant_m"] = r.segment.far_slant_m;
  out["far_law"] = std::string(to_string(r.segment.far_law));
  out["far_tolerance_m"] = r.far_tolerance_m;
  out["lights_in_segment"] = r.lights_in_segment;
  out["computed_visible_in_segment"] = r.computed_visible_in_segment;
  const ApproachPosition& p = r.position;
  out["position"] = {{"wheel_height_m", p.wheel_height_m},
                     {"eye_height_m", p.eye_height_m},
                     {"antenna_height_m", p.antenna_height_m},
                     {"eye_from_threshold_m", p.eye_along_m},
                     {"antenna_from_threshold_m", p.antenna_along_m},
                     {"glide_path_deg", p.glide_path_deg},
                     {"cutoff_depression_deg", p.cutoff_depression_deg}};
  Result modes = Result::object();
  for (const VgsModeResult& m : r.modes) {
    modes[std::string(to_string(m.mode))] = {{"lights_seen_in_segment", m.lights_seen_in_segment},
                                             {"near_end_lights", m.near_end_lights},
                                             {"near_end_seen", m.near_end_seen},
                                             {"far_end_seen_m", m.far_end_seen_m},
                                             {"near_pass", m.near_pass},
                                             {"far_pass", m.far_pass},
                                             {"pass", m.pass}};
  }
  out["modes"] = modes;
  Result lights = Result::array();
  for (const VgsLight& l : r.lights) {
    Result seen = Result::object();
    for (std::size_t k = 0; k < kQtgModeCount; ++k) {
      seen[std::string(to_string(kQtgModes[k]))] = l.seen[k];
    }
    lights.push_back({{"id", l.id},
                      {"kind", std::string(to_string(l.kind))},
                      {"ahead_m", l.ahead_m},
                      {"lateral_m", l.lateral_m},
                      {"visibility", l.visibility},
                      {"in_segment", l.in_segment},
                      {"computed_visible", l.computed_visible},
                      {"seen", seen}});
  }
  out["lights"] = lights;
  out["pass"] = r.pass;
  return out;
}

Result features_result(const std::vector<FeatureResult>& results) {
  Result items = Result::array();
  bool all = true;
  for (const FeatureResult& f : results) {
    Result modes = Result::object();
    for (const FeatureModeResult& m : f.modes) {
      modes[std::string(to_string(m.mode))] = {{"seen", m.seen},
                                               {"pass", f.applicable && m.seen},
                                               {"lights_seen", m.lights_seen},
                                               {"groups_seen", m.groups_seen},
                                               {"best_visibility", m.best_visibility}};
    }
    Result kinds = Result::array();
    for (const LightKind k : f.item.kinds) kinds.push_back(std::string(to_string(k)));
    items.push_back({{"item", f.item.item},
                     {"description", f.item.description},
                     {"distance_m", f.item.distance_m},
                     {"kinds", kinds},
                     {"lights_in_scene", f.lights_in_scene},
                     {"applicable", f.applicable},
                     {"eye_height_m", f.eye.up_m},
                     {"modes", modes},
                     {"pass", f.applicable ? Result(f.pass) : Result(nullptr)}});
    if (f.applicable) all = all && f.pass;
  }
  Result out;
  out["items"] = items;
  out["pass"] = all;
  return out;
}

Result lights_by_mode_result(std::span<const ModeVerification> modes) {
  Result out = Result::object();
  for (const ModeVerification& m : modes)
    out[std::string(to_string(m.mode))] = measurements_result(m);
  return out;
}

}  // namespace caligo::emulator
