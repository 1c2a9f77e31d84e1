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
