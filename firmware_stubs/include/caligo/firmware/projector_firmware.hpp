// The projector side of the protocol as firmware would run it (protocol/SPEC.md): the protocol
// state machine, reassembly of display lists from chunks, a committed list swapped in at the
// vertical sync of its field, status and fault counters, and a watchdog that blanks the beam
// when the host falls silent. All memory is taken when it is made: nothing is allocated after
// start-up (a test proves it), and nothing on its paths throws.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "caligo/firmware/beam_sequencer.hpp"
#include "caligo/protocol/can.hpp"
#include "caligo/protocol/codec.hpp"
#include "caligo/protocol/messages.hpp"
#include "caligo/protocol/transport.hpp"

namespace caligo::firmware {

struct FirmwareConfig {
  std::uint32_t max_points = 4000;
  std::uint32_t max_chunk_payload = 16 + 4096 * 8;
  std::uint32_t field_period_ns = 16666667;  // 60 Hz
  std::uint32_t field_budget_ns = 2500000;
  std::uint32_t watchdog_timeout_ms = 100;
  std::uint16_t firmware_version = 0x0100;
  // The newest protocol version it speaks: 2 takes colour records, 1 is firmware from before
  // colour (it NAKs a version 2 frame as an unsupported version, and answers HELLO with 1).
  std::uint8_t max_version = protocol::kMaxVersion;
  int can_node = 1;  // 1..15
  BeamModel beam;    // the projector's timing and light, for its beam sequencer
};

// The test pattern (mode 2, protocol/SPEC.md): a 5 x 5 grid of lit points, DAC codes
// -24576..24576 in steps of 12288, drawn row by row from the top, serpentine (left to right, then
// right to left), point k (0..24) at intensity code k * 2048 — each point twice the energy of the
// one before. It shows the deflection's linearity (the grid), the code's exponent (the doubling)
// and the drawing order.
std::vector<protocol::WirePoint> test_pattern();

class ProjectorFirmware {
 public:
  explicit ProjectorFirmware(const FirmwareConfig& config = {});

  // Bytes of the host's stream as a transport received them, any amount, received at `now_ns`
  // (any monotonic clock), through the reader that keeps a frame cut between receptions: each
  // complete frame handled and each frame the reader rejects NAKed with its own reason, in the
  // order they came. `admit` sees each complete frame first and drops it by returning false (a
  // lossy link emulated, a log). Fed in slices of a maximal frame, each taken before the next:
  // the reader never passes its bound, so nothing throws and nothing is allocated. No bytes:
  // the frames the reader already holds (after its drop_partial()).
  template <class Admit>
  void receive(protocol::FrameReader& reader, std::span<const std::uint8_t> bytes,
               std::uint64_t now_ns, Admit&& admit) {
    constexpr std::size_t kSlice =
        protocol::kHeaderSize + protocol::kMaxPayload + protocol::kTrailerSize;
    std::size_t at = 0;
    do {  // (no bytes: what the reader holds, taken)
      const std::size_t k = std::min(kSlice, bytes.size() - at);
      reader.feed(bytes.subspan(at, k));
      at += k;
      while (const std::optional<protocol::Decoded> d = reader.next_or_rejection()) {
        if (d->status != protocol::DecodeStatus::frame) {
          reject(*d);
        } else if (admit(*d)) {
          handle(*d, now_ns);
        }
      }
    } while (at < bytes.size());
  }
  void receive(protocol::FrameReader& reader, std::span<const std::uint8_t> bytes,
               std::uint64_t now_ns) {
    receive(reader, bytes, now_ns, [](const protocol::Decoded&) { return true; });
  }
  // A frame the reader decoded, received at `now_ns`.
  void handle(const protocol::Decoded& frame, std::uint64_t now_ns) noexcept;
  // A frame the reader rejected: counted and NAKed with its reason.
  void reject(const protocol::Decoded& bad) noexcept;
  // The vertical sync that starts the next field: the watchdog looks at the host's silence, a
  // committed list whose field has come becomes the one drawn, and the beam sequencer runs the
  // field (its beam time is STATUS's last_beam_time_ns; a field cut at its budget is counted).
  void vsync(std::uint64_t now_ns) noexcept;
  // The watchdog between syncs.
  void tick(std::uint64_t now_ns) noexcept;

  // The CAN control plane (protocol/caligo.dbc), for this projector's node id: PROJ_CONTROL sets
  // mode, blank, intensity step and watchdog timeout; PROJ_HEARTBEAT feeds the watchdog. Frames
  // for other nodes are ignored; frames that do not decode are counted as rejected. Returns
  // whether the frame was taken.
  bool handle_can(const can_frame& f, std::uint64_t now_ns) noexcept;
  // PROJ_STATUS as this projector would send it now.
  [[nodiscard]] can_frame status_can() const noexcept;
  [[nodiscard]] int mode() const noexcept { return mode_; }

  // Reply frames produced since the last clear (ACK, NAK, CAPABILITIES, STATUS, PARAM_VALUE).
  [[nodiscard]] std::span<const std::uint8_t> replies() const {
    return {replies_.data(), reply_end_};
  }
  void clear_replies() noexcept { reply_end_ = 0; }

  // The list being drawn: empty when there is none, the beam is blanked or calligraphic drawing
  // is off (mode 0); the test pattern in mode 2.
  [[nodiscard]] std::span<const protocol::WirePoint> executing() const noexcept;
  [[nodiscard]] std::uint32_t executing_list_id() const noexcept { return list_id_[exec_]; }
  [[nodiscard]] bool blanked() const noexcept { return watchdog_blanked_ || host_blank_; }
  [[nodiscard]] protocol::Status status() const noexcept;
  [[nodiscard]] std::uint32_t field() const noexcept { return field_; }
  [[nodiscard]] int intensity_step() const noexcept { return intensity_step_; }
  // The beam commands of the field now being drawn (empty when nothing is).
  [[nodiscard]] std::span<const BeamCommand> beam() const noexcept { return beam_; }
  // The sequencer that made it: its beam time, and the commands cut at the budget.
  [[nodiscard]] const BeamSequencer& sequencer() const noexcept { return sequencer_; }
  [[nodiscard]] std::uint32_t fields_cut() const noexcept { return fields_cut_; }
  // When the last valid frame from the host came (the watchdog's reference).
  [[nodiscard]] std::uint64_t last_heard_ns() const noexcept { return last_valid_ns_; }
  [[nodiscard]] const FirmwareConfig& config() const noexcept { return config_; }

 private:
  void reply(const protocol::Message& m) noexcept;
  void ack(const protocol::Decoded& f) noexcept;
  void nak(std::uint32_t sequence, protocol::NakReason r, std::uint16_t detail) noexcept;
  void on_chunk(const protocol::Decoded& f, const protocol::ListChunk& c) noexcept;
  void on_commit(const protocol::Decoded& f, const protocol::Commit& c) noexcept;
  void on_param(const protocol::Decoded& f, protocol::Parameter p, std::int32_t value,
                bool set) noexcept;
  void start_assembly(std::uint32_t list_id, std::uint16_t chunks, std::uint32_t total,
                      std::uint8_t version) noexcept;

  FirmwareConfig config_;
  // Three list buffers: drawn, committed (waiting for its field), assembling.
  std::vector<protocol::WirePoint> points_[3];
  std::uint32_t list_id_[3] = {0, 0, 0};
  std::uint32_t list_size_[3] = {0, 0, 0};
  std::uint8_t list_version_[3] = {1, 1, 1};  // the version of the records each list came in
  int exec_ = 0, committed_ = 1, assembling_ = 2;
  bool have_committed_ = false;
  std::uint32_t commit_field_ = 0;
  // Reassembly of the list in `assembling_`.
  std::uint16_t asm_chunks_ = 0;
  std::uint32_t asm_chunks_seen_ = 0, asm_points_seen_ = 0;
  std::vector<std::uint8_t> chunk_seen_;  // by chunk index
  std::vector<std::uint8_t> point_seen_;  // by point index
  // State.
  std::uint32_t field_ = 0;
  std::uint64_t fields_drawn_ = 0;
  std::uint64_t last_valid_ns_ = 0;
  bool heard_ = false;
  bool watchdog_blanked_ = false, host_blank_ = false;
  int mode_ = 1, intensity_step_ = 5;
  std::uint32_t frames_rejected_ = 0, lists_lost_ = 0, watchdog_blanks_ = 0;
  std::uint32_t sequence_ = 0;
  std::uint8_t heartbeat_echo_ = 0;
  std::vector<std::uint8_t> replies_;
  std::size_t reply_end_ = 0;
  std::vector<protocol::WirePoint> pattern_;
  BeamSequencer sequencer_;
  std::span<const BeamCommand> beam_;
  std::uint32_t last_beam_time_ns_ = 0, fields_cut_ = 0;
};

}  // namespace caligo::firmware
