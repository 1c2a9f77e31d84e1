// The host's results in the one vocabulary every command prints them in (core/result.hpp).
#pragma once

#include "caligo/core/result.hpp"
#include "caligo/host/field_link.hpp"
#include "caligo/protocol/messages.hpp"

namespace caligo::host {

// A projector link's host-side ledger (LinkStats), the same keys in `send`, `run` and `ig`:
// lists_committed, lists_acked, lists_drawn, lists_lost, retransmits, refused, heartbeats,
// status_requests, latency_p50_s, latency_p99_s, latency_max_s.
Result link_stats_result(const LinkStats& stats);

// The link's device counts (FieldLink::device_counts), by their own names, into `out`.
void add_device_counts(Result& out, const FieldLink& link);

// A projector's own counts (its STATUS): fields, fields_drawn, current_list, frames_rejected,
// lists_lost, watchdog_blanks — what `projectord` prints at exit.
Result projector_status_result(const protocol::Status& status);

}  // namespace caligo::host
