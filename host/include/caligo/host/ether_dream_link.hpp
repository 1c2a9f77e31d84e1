// The host's side of an Ether Dream laser DAC (docs/ether-dream.md): each committed display list
// becomes the DAC's points for one field (calligraphic/dac.hpp), streamed over the DAC's TCP
// protocol and drawn again and again until the next list takes over at a field's end.
//
// A thread keeps the DAC fed: from each reply's buffer fullness (and the point rate since) it
// knows how full the buffer is, and tops it up to `buffer_target_s` of points with data
// commands, one in flight at a time (prepare, then data, then begin once the buffer holds half
// its target; stop when blanked). A list is `acked` when the DAC has taken its first points and
// `drawn` when the DAC's count of points played has passed its first whole pass; one replaced
// before its first points left is `lost`.
//
// What the DAC says is handled, never hung on: a NAK for a full buffer takes the points back to
// send again; a NAK for an invalid command with the DAC gone idle (its buffer ran dry) restarts
// the stream (prepare, the field from its start), counted; an emergency stop, a reply that does
// not parse or answers another command, no reply within `reply_timeout` or a broken connection
// fail the link (failure() says which) and close it — the frame loop goes on without it.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "caligo/calligraphic/dac.hpp"
#include "caligo/host/field_link.hpp"
#include "caligo/protocol/ether_dream.hpp"
#include "caligo/protocol/transport.hpp"

namespace caligo::host {

struct EtherDreamLinkOptions {
  std::chrono::milliseconds greeting_timeout{1000};
  std::chrono::milliseconds reply_timeout{500};
  // Kept in the DAC's buffer: 40 ms (1200 points of an Ether Dream's 1799 at 30 000 points/s)
  // carries the stream through 40 ms without the host's thread — a loaded machine's.
  double buffer_target_s = 0.040;
  std::uint16_t buffer_capacity = 1799;  // the DAC's buffer (an Ether Dream's; its broadcast says)
  std::size_t max_command_points = 600;  // points a data command carries at most
};

// What the DAC and the stream did (the link's device counts).
struct EtherDreamCounts {
  std::uint64_t points_sent = 0;  // taken by the DAC
  std::uint64_t points_played = 0;
  std::uint64_t data_commands = 0, pings = 0;
  std::uint64_t naks_full = 0, naks_invalid = 0;
  std::uint64_t underflows = 0;     // the DAC ran dry and stopped: the stream restarted
  std::uint64_t restarts = 0;       // prepares after the first
  std::uint64_t rate_changes = 0;   // point rates changed mid-stream (queued, then taken)
  std::uint64_t rates_refused = 0;  // rates the DAC would not queue
  std::uint32_t point_rate = 0;     // the DAC's, in its last reply
  std::uint32_t buffer_min = 0, buffer_max = 0;  // fullness seen in replies while playing
  std::size_t field_points = 0;                  // of the last field
  std::size_t lights_cut = 0;                    // in the last field (past its points)
  double worst_energy_error = 0.0;               // over every field (relative)
};

class EtherDreamLink final : public FieldLink {
 public:
  // Reads the DAC's greeting (LinkError when none comes within greeting_timeout, or it does not
  // parse) and starts the stream's thread; the DAC is prepared at the first commit.
  EtherDreamLink(std::unique_ptr<protocol::Transport> transport, const calligraphic::DacModel& dac,
                 const calligraphic::CalligraphicProjector& projector,
                 EtherDreamLinkOptions options = {});
  ~EtherDreamLink() override;
  EtherDreamLink(const EtherDreamLink&) = delete;
  EtherDreamLink& operator=(const EtherDreamLink&) = delete;

  std::uint32_t commit(std::span<const protocol::WirePoint> points) override;
  void poll(std::chrono::milliseconds timeout) override;
  bool wait_drawn(std::uint32_t id, std::chrono::milliseconds limit) override;
  // Only `blank`: 1 stops the DAC (the lasers off, the buffer emptied), 0 streams again.
  void set_parameter(protocol::Parameter parameter, std::int32_t value,
                     std::chrono::milliseconds limit = std::chrono::milliseconds(200)) override;
  // Waits up to `limit` for the newest list drawn, then stops the DAC and closes the link.
  void finish(std::chrono::milliseconds limit) override;
  // Changes the point rate mid-stream: queued at the DAC ('q'), taken from the next point sent
  // on (its control bit 15). A field's energies do not change (a light is lit the same share of
  // every field: e1 = peak / points per field); it is drawn point_rate / points times a second.
  void set_point_rate(std::uint32_t points_per_second);

  // The buffer ahead of the beam, the rest of the field being drawn and the list's own field,
  // and as much again to spare.
  [[nodiscard]] std::chrono::milliseconds drawn_within() const override;
  [[nodiscard]] LinkStats stats() const override;
  [[nodiscard]] std::uint32_t newest() const override;
  [[nodiscard]] std::string name() const override { return name_; }
  [[nodiscard]] std::optional<std::string> failure() const override;
  [[nodiscard]] std::vector<DeviceCount> device_counts() const override;
  [[nodiscard]] EtherDreamCounts counts() const;
  // The DAC's status in its last reply.
  [[nodiscard]] protocol::ether_dream::DacStatus last_status() const;

 private:
  struct Field {
    std::uint32_t id = 0;
    std::vector<protocol::ether_dream::Point> points;
  };
  void stream();
  // One command sent and its reply read (false: the link failed; failure_ says why).
  bool exchange(std::vector<std::uint8_t>& bytes, protocol::ether_dream::Command command,
                protocol::ether_dream::DacResponse& reply);
  void fail(const std::string& why);
  void account_played(const protocol::ether_dream::DacStatus& s);
  void stop_thread();

  std::unique_ptr<protocol::Transport> transport_;
  std::string name_;
  calligraphic::DacFieldConverter converter_;
  EtherDreamLinkOptions options_;
  std::vector<calligraphic::DacPoint> scratch_;  // the converter's output, reused

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::shared_ptr<const Field> pending_;  // committed, not yet taken by the stream
  std::uint32_t newest_ = 0, drawn_through_ = 0;
  bool blank_ = false, quit_ = false, closing_ = false;
  std::uint32_t wanted_rate_ = 0;  // asked for by set_point_rate (0: the model's)
  std::optional<std::string> failure_;
  LinkStats stats_;
  EtherDreamCounts counts_;
  protocol::ether_dream::DacStatus status_;
  std::thread thread_;

  // The stream thread's own.
  std::shared_ptr<const Field> current_;
  std::size_t cursor_ = 0;         // the next point of current_ to send
  bool first_pass_sent_ = false;   // current_'s first pass has all been taken
  std::uint32_t acked_id_ = 0;     // the last list whose first points the DAC took
  std::uint64_t sent_ = 0;         // points taken since the link began (across restarts)
  std::uint64_t played_base_ = 0;  // points played before the last prepare
  std::deque<std::pair<std::uint32_t, std::uint64_t>> passes_;  // list id, sent_ at its end
};

}  // namespace caligo::host
