// A Helios laser DAC as its firmware runs (docs/helios.md): double-buffered frames — the frame
// playing loops at its point rate until the one buffered behind it begins at the end of a pass
// (at once with the start-immediately flag; a single-mode frame plays once and stops) — its
// status (ready while the buffer is free), stop and shutter, its name and firmware version.
// What arrives on its USB endpoints is given to it whole: a frame's bulk transfer, a control
// packet. Refused frames (sent while the buffer was full) and malformed ones are counted.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "caligo/protocol/helios.hpp"

namespace caligo::firmware {

struct HeliosDacCounters {
  std::uint64_t frames_received = 0;  // taken (played or buffered)
  std::uint64_t points_received = 0;
  std::uint64_t points_played = 0;
  std::uint64_t frames_refused = 0;  // the buffer was full
  std::uint64_t bad_frames = 0;      // did not parse
  std::uint64_t status_polls = 0;
  std::uint64_t stops = 0;
  std::uint64_t bad_controls = 0;
};

class HeliosDac {
 public:
  explicit HeliosDac(std::string name = "caligo Helios", std::uint32_t firmware_version = 6);

  // One bulk OUT transfer, whole.
  void frame(std::span<const std::uint8_t> bytes);
  // One control packet; the answer the DAC sends on its interrupt IN endpoint, if it asks one.
  std::optional<std::vector<std::uint8_t>> control(std::span<const std::uint8_t> bytes);
  // Plays `seconds` of the DAC's clock: the playing frame's points at its rate into
  // `sink(point)`; fractions of a point carry over.
  template <typename Sink>
  void play(double seconds, Sink&& sink) {
    if (playing_.points.empty()) return;
    clock_s_ += seconds;
    while (!playing_.points.empty() && clock_s_ * playing_.point_rate >= 1.0) {
      clock_s_ -= 1.0 / playing_.point_rate;
      sink(playing_.points[position_]);
      ++counters_.points_played;
      if (++position_ == playing_.points.size()) end_of_pass();
    }
  }

  [[nodiscard]] bool ready() const { return !buffered_.has_value(); }
  [[nodiscard]] bool playing() const { return !playing_.points.empty(); }
  [[nodiscard]] std::uint16_t point_rate() const { return last_rate_; }
  [[nodiscard]] bool shutter_open() const { return shutter_; }
  [[nodiscard]] const HeliosDacCounters& counters() const { return counters_; }
  [[nodiscard]] const std::string& name() const { return name_; }

  // Told every point of every frame taken (a plain function and its context).
  using PointObserver = void (*)(void* context, const protocol::helios::Point& p);
  void observe_received(PointObserver observer, void* context) {
    observer_ = observer;
    observer_context_ = context;
  }

 private:
  void end_of_pass();

  std::string name_;
  std::uint32_t firmware_;
  protocol::helios::Frame playing_;
  std::optional<protocol::helios::Frame> buffered_;
  std::size_t position_ = 0;
  double clock_s_ = 0.0;
  std::uint16_t last_rate_ = 0;
  bool shutter_ = false;
  HeliosDacCounters counters_;
  PointObserver observer_ = nullptr;
  void* observer_context_ = nullptr;
};

}  // namespace caligo::firmware
