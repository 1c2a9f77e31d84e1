#include "caligo/host/results.hpp"

#include <variant>

namespace caligo::host {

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

}  // namespace caligo::host
