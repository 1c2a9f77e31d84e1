#include "caligo/host/results.hpp"

#include <variant>

#include "caligo/core/schedule_results.hpp"

namespace caligo::host {
namespace {

// An eye in the scene frame, as the log lines give it.
Result eye_result(const EyePoint& e) {
  return {{"east_m", e.east_m},
          {"north_m", e.north_m},
          {"up_m", e.up_m},
          {"heading_deg", e.heading_deg},
          {"pitch_deg", e.pitch_deg}};
}

}  // namespace

Result link_stats_result(const LinkStats& s) {
  Result r;
  r["lists_committed"] = s.committed;
  r["lists_acked"] = s.acked;
  r["lists_drawn"] = s.drawn;
  r["lists_lost"] = s.lost;
  r["retransmits"] = s.retransmits;
  r["refused"] = s.refused;
  r["heartbeats"] = s.heartbeats;
  r["status_requests"] = s.status_requests;
  r["latency_p50_s"] = s.latency_p50_s;
  r["latency_p99_s"] = s.latency_p99_s;
  r["latency_max_s"] = s.latency_max_s;
  return r;
}

void add_device_counts(Result& out, const FieldLink& link) {
  for (const auto& [name, value] : link.device_counts()) {
    std::visit([&, key = name](auto v) { out[key] = v; }, value);
  }
}

Result projector_results(const std::vector<std::unique_ptr<FieldLink>>& links,
                         const std::vector<LinkStats>& stats, const std::vector<std::string>& urls,
                         int first_channel) {
  Result projectors = Result::array();
  for (std::size_t c = 0; c < links.size(); ++c) {
    if (!links[c]) continue;
    Result p = {{"channel", first_channel + static_cast<int>(c)}, {"projector", urls[c]}};
    p.update(link_stats_result(stats[c]));
    p["failure"] = links[c]->failure() ? Result(*links[c]->failure()) : Result();
    add_device_counts(p, *links[c]);
    projectors.push_back(std::move(p));
  }
  return projectors;
}

Result ig_result(const IgSummary& s) {
  Result out;
  out["host_frames"] = s.host_frames;
  out["ig_frames"] = s.ig_frames;
  out["frames_skipped"] = s.frames_skipped;
  out["sof_sent"] = s.sof_sent;
  out["cigi_packets"] = s.cigi_packets;
  out["cigi_bad"] = s.cigi_bad;
  out["cigi_skipped"] = s.cigi_skipped;
  out["cigi_ignored"] = s.cigi_ignored;
  out["bad_reasons"] = s.bad_reasons;
  out["ig_messages"] = s.messages;
  out["sof_latency_p50_s"] = s.sof_latency_p50_s;
  out["sof_latency_p99_s"] = s.sof_latency_p99_s;
  out["sof_latency_max_s"] = s.sof_latency_max_s;
  out.update(link_stats_result(s.total));
  return out;
}

Result cigi_host_result(const CigiHostSummary& s) {
  Result out;
  out["frames_sent"] = s.frames_sent;
  out["sof_received"] = s.sof_received;
  out["frames_acknowledged"] = s.frames_acknowledged;
  out["bad_datagrams"] = s.bad_datagrams;
  out["ig_messages"] = s.ig_messages;
  out["interrupted"] = s.interrupted;
  out["elapsed_s"] = s.elapsed_s;
  return out;
}

Result projector_status_result(const protocol::Status& s) {
  Result r;
  r["fields"] = s.field;
  r["fields_drawn"] = s.fields_drawn;
  r["current_list"] = s.current_list;
  r["frames_rejected"] = s.frames_rejected;
  r["lists_lost"] = s.lists_lost;
  r["watchdog_blanks"] = s.watchdog_blanks;
  return r;
}

Result loop_frame_result(const LoopFrame& lf) {
  const HostFrame& f = *lf.frame;
  double used = 0.0;
  for (const HostChannel& c : f.channels) used = std::max(used, c.field.used_s);
  return {
      {"frame", lf.number},
      {"t_s", lf.t_s},
      {"eye", eye_result(lf.eye)},
      {"rvr_m", lf.conditions->rvr.value()},
      {"sigma_per_m", lf.conditions->extinction.sigma.value()},
      {"background_cd_m2", lf.conditions->background.value()},
      {"light_step", lf.conditions->light_steps.all},
      {"lights_drawn", {{"raster", f.raster_lights()}, {"calligraphic", f.calligraphic_lights()}}},
      {"shed", f.shed()},
      {"farthest_visible_m", farthest_result(f.schedule.farthest_visible_m)},
      {"field_time_used_s", used},
      {"stage_s",
       {{"schedule", f.stage_s.schedule},
        {"background", f.stage_s.background},
        {"field", f.stage_s.field},
        {"raster", f.stage_s.surfaces + f.stage_s.lights + f.stage_s.video},
        {"send", lf.send_s}}}};
}

Result ig_frame_result(const IgFrame& f, bool light_ids, int channel) {
  Result line = loop_frame_result(f.loop);
  line["host_frame"] = f.host_frame;
  line["ig_frame"] = f.ig_frame;
  line["cigi_packets"] = f.cigi_packets;
  line["cigi_bad"] = f.cigi_bad;
  line["calligraphic"] = f.calligraphic;
  if (light_ids) {
    Result raster = Result::array(), beam = Result::array();
    for (const HostChannel& c : f.loop.frame->channels) {
      for (const ScheduledLight& l : c.raster_lights) raster.push_back(l.id);
      for (const ScheduledLight& l : c.calligraphic_lights) beam.push_back(l.id);
    }
    line["light_ids"] = {{"raster", raster}, {"calligraphic", beam}};
    line["channel"] = channel;
  }
  return line;
}

Result host_frame_sent_result(const HostFrameSent& f) {
  return {{"host_frame", f.host_frame},
          {"t_s", f.t_s},
          {"eye", eye_result(f.eye)},
          {"ownship",
           {{"lat", f.ownship.lat_deg},
            {"lon", f.ownship.lon_deg},
            {"alt_m", f.ownship.height_m},
            {"yaw_deg", f.attitude.yaw_deg},
            {"pitch_deg", f.attitude.pitch_deg},
            {"roll_deg", f.attitude.roll_deg}}}};
}

Result loop_result(const LoopSummary& s, long long frames_asked, double rate_hz,
                   std::size_t channels) {
  Result out;
  out["frames"] = s.frames;
  out["frames_asked"] = frames_asked;
  out["interrupted"] = s.interrupted;
  out["rate_hz"] = rate_hz;
  out["channel_count"] = channels;
  out.update(link_stats_result(s.total));
  out["link_errors"] = s.link_errors;
  out["stage_s"] = {{"schedule", s.stage_s.schedule}, {"background", s.stage_s.background},
                    {"field", s.stage_s.field},       {"raster", s.stage_s.raster},
                    {"send", s.stage_s.send},         {"frame", s.stage_s.frame}};
  out["elapsed_s"] = s.elapsed_s;
  return out;
}

}  // namespace caligo::host
