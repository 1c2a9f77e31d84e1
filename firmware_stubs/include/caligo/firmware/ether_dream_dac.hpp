// An Ether Dream laser DAC as its firmware runs (docs/ether-dream.md): the playback state
// machine, the point buffer and the point clock, behind the protocol codec. Fed the host's TCP
// bytes, it answers each command as the DAC does (ACK, or NAK full / invalid / stop condition);
// played for a span of its clock, it takes points from the buffer at the point rate, changing
// rate where a point asks, and counts an underrun when the buffer runs dry while playing.
//
// As the projector firmware: all memory taken when it is made (the buffer, the rate queue, a
// partial command's bytes), nothing allocated or thrown afterwards.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "caligo/protocol/ether_dream.hpp"
#include "caligo/protocol/transport.hpp"

namespace caligo::firmware {

struct EtherDreamDacConfig {
  std::uint16_t buffer_capacity = 1799;  // points (an Ether Dream 2's)
  std::uint32_t max_point_rate = 100000;
  std::array<std::uint8_t, 6> mac{0x00, 0x04, 0xA3, 0xCA, 0x11, 0x60};
  std::uint16_t hardware_revision = 2, software_revision = 2;
};

struct EtherDreamDacCounters {
  std::uint64_t points_received = 0;  // points the data commands brought, accepted
  std::uint64_t points_played = 0;
  std::uint64_t underruns = 0;  // the buffer ran dry while playing
  std::uint64_t overflows = 0;  // data commands refused for want of room ('F')
  std::uint64_t naks = 0;       // every NAK sent
  std::uint64_t emergency_stops = 0;
  std::uint64_t invalid_bytes = 0;  // bytes that began no command
};

class EtherDreamDac {
 public:
  explicit EtherDreamDac(const EtherDreamDacConfig& config = {});

  // The reply the DAC sends when a host connects (as to a ping).
  void greet(std::vector<std::uint8_t>& replies) const;
  // Takes the host's bytes: every complete command is done and its 22-byte reply appended to
  // `replies` (reserve room: one reply per command); the tail of a command not yet whole is kept
  // for the next call. Returns the commands done.
  std::size_t receive(std::span<const std::uint8_t> bytes, std::vector<std::uint8_t>& replies);
  // Plays `seconds` of the DAC's clock: points leave the buffer at the point rate into `sink`
  // (played(point) for each). Fractions of a point carry over to the next call.
  template <typename Sink>
  void play(double seconds, Sink&& sink) {
    if (status_.playback != protocol::ether_dream::PlaybackState::playing) return;
    clock_s_ += seconds;
    protocol::ether_dream::Point p;
    while (next_due(p)) sink(p);
  }
  // Host silence, or a closed connection: the DAC stops (idle, buffer emptied) as it does when
  // its control connection ends.
  void disconnect();
  // The light engine's own emergency stop (its interlock): as the emergency stop command, but
  // not asked for — every command but clearing it is then refused with '!'.
  void trip_emergency_stop();

  // Told every point a data command brings, once accepted into the buffer (a plain function and
  // its context: nothing to allocate).
  using PointObserver = void (*)(void* context, const protocol::ether_dream::Point& p);
  void observe_received(PointObserver observer, void* context) {
    observer_ = observer;
    observer_context_ = context;
  }

  [[nodiscard]] const protocol::ether_dream::DacStatus& status() const { return status_; }
  [[nodiscard]] const EtherDreamDacCounters& counters() const { return counters_; }
  [[nodiscard]] protocol::ether_dream::Broadcast broadcast() const;
  // The point rate last played (begun or changed to), 0 before any.
  [[nodiscard]] std::uint32_t last_point_rate() const { return last_rate_; }

 private:
  void execute(const protocol::ether_dream::ParsedCommand& c, std::vector<std::uint8_t>& replies);
  void halt();  // the light engine to emergency stop: idle, the buffer emptied
  void reply(std::vector<std::uint8_t>& replies, protocol::ether_dream::Response r,
             std::uint8_t command);
  // The next point whose time has come on the clock, at the rate in force for it (a point that
  // asks for the next queued rate is played at that rate); false when none is due, or the buffer
  // ran dry (an underrun: the DAC stops).
  bool next_due(protocol::ether_dream::Point& p);

  EtherDreamDacConfig config_;
  protocol::ether_dream::DacStatus status_;
  EtherDreamDacCounters counters_;
  std::vector<protocol::ether_dream::Point> ring_;  // buffer_capacity points
  std::size_t head_ = 0, count_ = 0;
  std::array<std::uint32_t, 16> rate_queue_{};
  std::size_t rate_head_ = 0, rate_count_ = 0;
  bool head_rate_taken_ = false;       // the buffer's first point has had its queued rate
  std::vector<std::uint8_t> partial_;  // a command's first bytes, awaiting the rest
  PointObserver observer_ = nullptr;
  void* observer_context_ = nullptr;
  double clock_s_ = 0.0;  // the DAC clock not yet spent on points
  std::uint32_t last_rate_ = 0;
};

// Faults the emulated DAC can be told to have, for tests of the host's handling.
struct EtherDreamFaults {
  std::uint64_t emergency_stop_after_points = 0;  // the light engine trips then (0: never)
  std::uint64_t silent_after_commands = 0;        // then it answers nothing more (0: never)
};

// One host served: the greeting, its commands answered as they come, the DAC's clock played on
// the steady clock, until the host goes or `stop` is set; the DAC then disconnected (idle, its
// buffer emptied) as the real one is when its connection ends. Returns how the host went (the
// transport's error), empty when stopped. Each point played goes to `played` when given.
using PlayedObserver = void (*)(void* context, const protocol::ether_dream::Point& p);
std::string serve_ether_dream(protocol::Transport& link, EtherDreamDac& dac,
                              const std::atomic<bool>& stop, const EtherDreamFaults& faults = {},
                              PlayedObserver played = nullptr, void* played_context = nullptr);

}  // namespace caligo::firmware
