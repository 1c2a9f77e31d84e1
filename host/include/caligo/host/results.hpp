// The host's results in the one vocabulary every command prints them in (core/result.hpp).
#pragma once

#include <memory>
#include <string>
#include <vector>
#include "caligo/core/result.hpp"

#include "caligo/host/cigi_host.hpp"
#include "caligo/host/field_link.hpp"
#include "caligo/host/frame_loop.hpp"
#include "caligo/host/image_generator.hpp"
#include "caligo/protocol/messages.hpp"

namespace caligo::host {

// A projector link's host-side ledger (LinkStats), the same keys in `send`, `run` and `ig`:
// lists_committed, lists_acked, lists_drawn, lists_lost, retransmits, refused, heartbeats,
// status_requests, latency_p50_s, latency_p99_s, latency_max_s.
Result link_stats_result(const LinkStats& stats);

// The link's device counts (FieldLink::device_counts), by their own names, into `out`.
void add_device_counts(Result& out, const FieldLink& link);

// Each channel's projector link as `run` and `ig` print it in `projectors[]`: `channel` (the
// slot's index plus `first_channel`), `projector` (its URL), the ledger's keys, `failure` (the
// link's error or null) and the device's own counts. Slots without a link are left out.
Result projector_results(const std::vector<std::unique_ptr<FieldLink>>& links,
                         const std::vector<LinkStats>& stats, const std::vector<std::string>& urls,
                         int first_channel);

// `caligo ig`'s summary: host and IG frames, CIGI counts and bad reasons, Start of Frame
// latencies, the links' total ledger (without projectors[] and what the command adds).
Result ig_result(const IgSummary& s);

// `caligo cigi-host`'s summary.
Result cigi_host_result(const CigiHostSummary& s);

// A projector's own counts (its STATUS): fields, fields_drawn, current_list, frames_rejected,
// lists_lost, watchdog_blanks — what `projectord` prints at exit.
Result projector_status_result(const protocol::Status& status);

// One frame of a --log file (JSON Lines; docs/command-line.md, `caligo run`, `caligo ig`): the
// frame, its time, the eye, the conditions, the lights drawn by path, the farthest visible light
// of each kind, the field's beam time and the stage times.
Result loop_frame_result(const LoopFrame& frame);

// One frame of `caligo ig --log`: loop_frame_result's keys with host_frame, ig_frame,
// cigi_packets, cigi_bad, calligraphic; with `light_ids` the ids drawn by path and `channel` (the
// 1-based channel drawn).
Result ig_frame_result(const IgFrame& f, bool light_ids, int channel);

// One frame of `caligo cigi-host --log`: host_frame, t_s, the eye meant in the scene frame and the
// ownship sent (lat, lon, alt_m, yaw/pitch/roll).
Result host_frame_sent_result(const HostFrameSent& f);

// `caligo run`'s summary before its projectors[] and conditions: frames run and asked, whether
// interrupted, the rate, the channels, the links' total ledger, their errors, the stage times
// and the time elapsed.
Result loop_result(const LoopSummary& s, long long frames_asked, double rate_hz,
                   std::size_t channels);

}  // namespace caligo::host
