// The projector's own clock: the vertical syncs of its fields at the field period and, between
// them, the watchdog's ticks at 1 kHz. Ticking only at the syncs would let host silence go
// unnoticed for up to a field (16.7 ms at 60 Hz) past the watchdog's timeout; with the ticks the
// beam blanks within a millisecond of it (protocol/SPEC.md, Sessions).
#pragma once

#include <chrono>

namespace caligo::firmware {

class FieldClock {
 public:
  using Clock = std::chrono::steady_clock;
  enum class Event { none, tick, vsync };

  FieldClock(std::chrono::nanoseconds field_period, Clock::time_point start,
             std::chrono::nanoseconds tick_period = std::chrono::milliseconds(1));

  // When the next event is due.
  [[nodiscard]] Clock::time_point next() const;
  // What to wait for a host's bytes before the next event: at least 1 ms, so a daemon never spins.
  [[nodiscard]] std::chrono::milliseconds wait(Clock::time_point now) const;
  // The event due at `now`: a vertical sync when one has come (one a call: a late daemon
  // catches up sync by sync, none skipped), else a tick when one has, else none.
  Event take(Clock::time_point now);

 private:
  std::chrono::nanoseconds period_, tick_period_;
  Clock::time_point next_sync_, next_tick_;
};

}  // namespace caligo::firmware
