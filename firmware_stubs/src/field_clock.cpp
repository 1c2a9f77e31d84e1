#include "caligo/firmware/field_clock.hpp"

#include <algorithm>

namespace caligo::firmware {

FieldClock::FieldClock(std::chrono::nanoseconds field_period, Clock::time_point start,
                       std::chrono::nanoseconds tick_period)
    : period_(field_period),
      tick_period_(tick_period),
      next_sync_(start + field_period),
      next_tick_(start + tick_period) {}

FieldClock::Clock::time_point FieldClock::next() const {
  return std::min(next_sync_, next_tick_);
}

std::chrono::milliseconds FieldClock::wait(Clock::time_point now) const {
  const auto left = std::chrono::ceil<std::chrono::milliseconds>(next() - now);
  return std::max(left, std::chrono::milliseconds(1));
}

FieldClock::Event FieldClock::take(Clock::time_point now) {
  if (now >= next_sync_) {
    next_sync_ += period_;
    next_tick_ = now + tick_period_;
    return Event::vsync;
  }
  if (now >= next_tick_) {
    next_tick_ = now + tick_period_;
    return Event::tick;
  }
  return Event::none;
}

}  // namespace caligo::firmware
