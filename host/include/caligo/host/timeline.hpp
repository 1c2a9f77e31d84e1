// What changes from frame to frame: the eye (a straight-in approach, a trajectory from a CSV file,
// or a fixed eye) and the instructor's conditions (RVR, background, light step) from a TOML
// timeline. Formats in docs/timeline.md.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "caligo/core/scene.hpp"
#include "caligo/core/view.hpp"

namespace caligo::host {

// A file that does not hold a trajectory or a timeline: "file:line: what".
class TimelineError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A straight-in approach to a runway end: the eye on the extended centreline `from_m` before the
// threshold, descending on the glide slope toward the aiming point (core/view.hpp, 304.8 m past
// the threshold) at a constant ground speed, down to the eye's height over the runway at
// touchdown (kEyeHeightOnGroundM; the flare is not modelled), then a roll-out along the
// centreline at a constant deceleration to a stop — harder than set when the set one would run
// within 100 m of the runway's far end (or past it): the eye always stops on the runway.
struct ApproachPath {
  double from_m = 3000.0;
  double glide_slope_deg = 3.0;
  double speed_m_s = 70.0;
  double deceleration_m_s2 = 2.0;
  void validate() const;  // std::invalid_argument naming the field
};

class Trajectory {
 public:
  static Trajectory fixed(const EyePoint& eye);
  static Trajectory approach(const RunwayEnd& end, const ApproachPath& path);
  // CSV: a header line `t_s,east_m,north_m,up_m,heading_deg,pitch_deg,roll_deg`, then one row a
  // sample, t_s strictly increasing; the eye between samples is interpolated linearly (heading
  // the short way round). TimelineError "file:line: what" on a bad row.
  static Trajectory from_csv(const std::string& path);
  static Trajectory parse_csv(const std::string& text, const std::string& name);

  [[nodiscard]] EyePoint at(double t_s) const;
  // Where it ends (the approach: at the stop; a CSV: its last sample; fixed: never, 0).
  [[nodiscard]] double duration_s() const { return duration_s_; }
  // For the approach: seconds from the start to touchdown (0 otherwise).
  [[nodiscard]] double touchdown_s() const { return touchdown_s_; }

 private:
  struct Sample {
    double t_s;
    EyePoint eye;
  };
  std::vector<Sample> samples_;  // one: fixed
  std::optional<RunwayEnd> end_;
  ApproachPath path_;
  double duration_s_ = 0.0, touchdown_s_ = 0.0;
};

// The instructor's settings over time: keyframes whose RVR and background are interpolated
// linearly between them (held before the first and after the last) and whose light step holds
// from its keyframe on. A setting no keyframe gives stays as the command line set it.
struct ConditionKey {
  double t_s = 0.0;
  std::optional<double> rvr_m;
  std::optional<double> background_cd_m2;
  std::optional<int> light_step;
};

struct ConditionTimeline {
  std::vector<ConditionKey> keys;  // t_s increasing
  std::optional<double> duration_s;

  static ConditionTimeline load(const std::string& path);
  static ConditionTimeline parse(const std::string& text, const std::string& name);

  [[nodiscard]] std::optional<double> rvr_m(double t_s) const;
  [[nodiscard]] std::optional<double> background_cd_m2(double t_s) const;
  [[nodiscard]] std::optional<int> light_step(double t_s) const;
};

}  // namespace caligo::host
