#include "caligo/setup/run_settings.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "caligo/core/units.hpp"
#include "caligo/setup/settings.hpp"

namespace caligo::setup {

host::Trajectory TrajectorySettings::resolve(const RunwayEnd* end,
                                             const std::string& default_from) const {
  if (!trajectory.empty())
    return read_setting("--trajectory", trajectory, host::Trajectory::from_csv);
  if (end == nullptr) {
    throw setting_error("--approach-from", "the scene has no runway; give --eye or --trajectory");
  }
  host::ApproachPath path;
  const std::string& from = approach_from.empty() ? default_from : approach_from;
  path.from_m = read_setting("--approach-from", from, parse_length).value();
  path.glide_slope_deg = read_setting("--glide-slope", glide_slope, parse_degrees);
  path.speed_m_s = read_setting("--speed", speed, parse_speed_m_s);
  return read_setting("--approach-from", from,
                      [&](const std::string&) { return host::Trajectory::approach(*end, path); });
}

double read_rate_setting(const std::string& option, const std::string& text) {
  const double hz = read_setting(option, text, parse_frequency_hz);
  if (hz > 1000.0) throw setting_error(option, "at most 1000 Hz");
  return hz;
}

long long resolve_frame_count(long long frames, const std::string& duration, double rate_hz,
                              std::optional<double> timeline_s, double trajectory_s) {
  if (frames > 0 && !duration.empty()) {
    throw setting_error("--frames", "give --frames or --duration, not both");
  }
  if (!duration.empty()) {
    const double d = read_setting("--duration", duration, parse_duration_s);
    return std::max(1LL, static_cast<long long>(std::ceil(d * rate_hz)));
  }
  if (frames > 0) return frames;
  const double d = timeline_s ? *timeline_s : trajectory_s;
  if (!(d > 0.0)) {
    throw setting_error("--frames",
                        "the eye is fixed and no timeline gives a duration; give --frames or "
                        "--duration");
  }
  return static_cast<long long>(std::floor(d * rate_hz)) + 1;
}

}  // namespace caligo::setup
