// The settings of a run over time (`caligo run`, `caligo cigi-host`, and what embeds them): the
// eye's trajectory (a file, or a straight-in approach), the frame rate and how many frames.
// Errors are SettingError naming the option, as the command line spells it.
#pragma once

#include <optional>
#include <string>

#include "caligo/core/scene.hpp"
#include "caligo/host/timeline.hpp"

namespace caligo::setup {

// --trajectory (CSV, docs/timeline.md), or --approach-from with --glide-slope and --speed.
struct TrajectorySettings {
  std::string trajectory;
  std::string approach_from;  // empty: the caller's default distance
  std::string glide_slope = "3deg";
  std::string speed = "70m/s";

  // The file's trajectory when one is given; else the approach to `end` from `approach_from`
  // (or `default_from`). Without an end (a scene with no runway): the SettingError says so.
  [[nodiscard]] host::Trajectory resolve(const RunwayEnd* end,
                                         const std::string& default_from) const;
};

// --rate: a frame rate (Hz), above 0 and at most 1000 Hz.
double read_rate_setting(const std::string& option, const std::string& text);

// How many frames: --frames (> 0), or --duration (s, min) at the rate, or else the timeline's
// duration or the trajectory's (the timeline's when it has one: a fixed eye and no timeline
// need --frames or --duration).
long long resolve_frame_count(long long frames, const std::string& duration, double rate_hz,
                              std::optional<double> timeline_s, double trajectory_s);

}  // namespace caligo::setup
