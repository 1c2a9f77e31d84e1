// The host's side of one projector (protocol/SPEC.md): HELLO and the version it answers, display
// lists committed for the projector's next field and sent again when refused or unanswered,
// pacing by the projector's field clock (the host is not genlocked: it waits to see its last list
// drawn before committing the next, so none is superseded unseen), HEARTBEATs while the host has
// nothing else to say, PARAM_SET (blank, mode, intensity step), STATUS polling and the latency of
// every commit. Over any transport: in-process, TCP, USB.
//
// Accounting (what `caligo run` reports): a list is `acked` when its COMMIT was acknowledged,
// `drawn` when a STATUS from the projector showed it being drawn, and `lost` otherwise — whatever
// the reason (refused after every retransmit, superseded, or drawn but never seen): a loss is
// never silent. A link's memory does not grow with its fields: lists are remembered for the last
// kWindow ids (counts for all of them), commit latencies in a histogram of 1 % bins.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <stdexcept>
#include <vector>

#include "caligo/host/field_link.hpp"
#include "caligo/protocol/messages.hpp"
#include "caligo/protocol/transport.hpp"

namespace caligo::host {

struct LinkOptions {
  std::chrono::milliseconds hello_timeout{1000};
  // A commit unanswered this long (it, or its ACK, was lost) is treated as refused.
  std::chrono::milliseconds commit_timeout{10};
  int max_retransmits = 2;  // per list, while it is the newest
  // A HEARTBEAT when the host has sent nothing for this long (the projector's watchdog blanks
  // after 100 ms of silence by default).
  std::chrono::milliseconds heartbeat_period{25};
  // While waiting to see a list drawn, a STATUS_REQUEST this often.
  std::chrono::milliseconds status_period{2};
  // The newest protocol version HELLO offers (1: white points only; 2: colour per point).
  std::uint16_t max_version = protocol::kMaxVersion;
};

class ProjectorLink final : public FieldLink {
 public:
  using Clock = std::chrono::steady_clock;
  // How many of the newest list ids the link remembers (acked, drawn, sent again).
  static constexpr std::uint32_t kWindow = 1024;

  // Sends HELLO for versions 1..max_version and waits for CAPABILITIES; LinkError when none
  // comes or its version is outside that range. The session then speaks the projector's choice:
  // with version 1 the lists go in white records (the projector draws every light white), with
  // 2 in colour records.
  explicit ProjectorLink(std::unique_ptr<protocol::Transport> transport, LinkOptions options = {});

  [[nodiscard]] const protocol::Capabilities& capabilities() const { return caps_; }
  // The protocol version the session speaks.
  [[nodiscard]] std::uint8_t version() const { return version_; }

  // Commits a display list for the projector's next field (an empty list parks the beam) and
  // returns its id (1, 2, ...). LinkError when it exceeds the projector's point limit.
  std::uint32_t commit(std::span<const protocol::WirePoint> points) override;

  // Reads what the projector sent, sends refused commits again and heartbeats when due, for at
  // most `timeout` (0: what is there now).
  void poll(std::chrono::milliseconds timeout) override;

  // Field-clock pacing: polls (asking for STATUS) until list `id` has been seen drawn, `limit`
  // has passed, or the list was refused on every retransmit. Returns whether it was seen.
  bool wait_drawn(std::uint32_t id, std::chrono::milliseconds limit) override;

  // PARAM_SET, waiting up to `limit` for its ACK; LinkError when refused or unanswered.
  void set_parameter(protocol::Parameter parameter, std::int32_t value,
                     std::chrono::milliseconds limit = std::chrono::milliseconds(200)) override;

  // The last answers: waits up to `limit` for the last list to be seen drawn, then counts what
  // was never seen drawn as lost.
  void finish(std::chrono::milliseconds limit) override;

  [[nodiscard]] LinkStats stats() const override;
  // protocol_version and the projector's last STATUS: projector_fields_drawn, _lists_lost,
  // _frames_rejected, _watchdog_blanks (0 before any came).
  [[nodiscard]] std::vector<DeviceCount> device_counts() const override;
  [[nodiscard]] const std::optional<protocol::Status>& last_status() const { return status_; }
  [[nodiscard]] std::uint32_t newest() const override { return newest_; }
  // Whether list `id` (one of the last kWindow) was seen drawn.
  [[nodiscard]] bool seen_drawn(std::uint32_t id) const { return drawn_.count(id) != 0; }
  [[nodiscard]] std::string name() const override { return transport_->name(); }
  // The link failed (the projector gone, the cable pulled): what the transport said. From then
  // on the link is inert — commits are counted, and lost; nothing is sent or read — so that one
  // projector's failure does not stop the others' frame loop.
  [[nodiscard]] std::optional<std::string> failure() const override { return failure_; }

 private:
  void send(std::span<const std::uint8_t> bytes);
  void send_list(std::uint32_t id);
  void read(std::chrono::milliseconds timeout);
  void resend_refused();
  void heartbeat_if_due();
  void forget_old();
  void add_latency(double seconds);
  [[nodiscard]] double latency_quantile(double q) const;

  std::unique_ptr<protocol::Transport> transport_;
  LinkOptions options_;
  protocol::FrameReader reader_;
  std::vector<std::uint8_t> buf_;
  protocol::Capabilities caps_;
  std::size_t points_per_chunk_ = 1;
  std::uint8_t version_ = protocol::kVersion;
  std::uint32_t sequence_ = 1;
  std::uint32_t newest_ = 0;
  std::vector<protocol::WirePoint> newest_points_;  // kept for retransmits
  struct Pending {
    std::uint32_t list_id;
    Clock::time_point sent;
  };
  std::map<std::uint32_t, Pending> commits_;  // commit sequence → list, while unanswered
  std::vector<std::uint32_t> refused_;        // list ids
  std::map<std::uint32_t, int> resent_;       // list id → times sent again (the window)
  std::set<std::uint32_t> acked_, drawn_;     // the window's list ids
  std::uint64_t acked_count_ = 0, drawn_count_ = 0;
  std::uint32_t given_up_ = 0;  // the newest list, refused on every retransmit
  std::map<std::uint32_t, std::int32_t> param_acks_;  // PARAM_SET sequence → 1 acked, -1 refused
  std::optional<protocol::Status> status_;
  // Commit latencies: bin k holds [1 us * 1.01^k, 1 us * 1.01^(k+1)); bin 0 everything below.
  static constexpr int kLatencyBins = 2100;  // to 1 us * 1.01^2100 = 1.2 s; the last holds more
  std::vector<std::uint64_t> latency_bins_ = std::vector<std::uint64_t>(kLatencyBins, 0);
  std::uint64_t latencies_ = 0;
  double latency_max_s_ = 0.0;
  Clock::time_point last_sent_;
  std::optional<Clock::time_point> partial_since_;
  std::optional<std::string> failure_;  // part of a frame pending since, link quiet
  LinkStats counts_;
};

}  // namespace caligo::host
