#include "caligo/host/timeline.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <toml++/toml.h>

#include "caligo/core/units.hpp"

namespace caligo::host {
namespace {

// Where the roll-out must have stopped by: this far before the runway's far end.
constexpr double kStopMarginM = 100.0;

std::string read_file(const std::string& path, const char* what) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw TimelineError(path + ": cannot read the " + what);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// Heading from a to b the short way round, a fraction u of the way.
double lerp_heading(double a, double b, double u) {
  double d = std::fmod(b - a, 360.0);
  if (d > 180.0) d -= 360.0;
  if (d < -180.0) d += 360.0;
  double h = std::fmod(a + u * d, 360.0);
  return h < 0.0 ? h + 360.0 : h;
}

}  // namespace

void ApproachPath::validate() const {
  if (!std::isfinite(from_m) || from_m < 0.0 || from_m > 100000.0) {
    throw std::invalid_argument("approach: start distance must lie in 0..100 km");
  }
  if (!std::isfinite(glide_slope_deg) || glide_slope_deg <= 0.0 || glide_slope_deg > 10.0) {
    throw std::invalid_argument("approach: glide slope must lie in (0, 10] degrees");
  }
  if (!std::isfinite(speed_m_s) || speed_m_s <= 0.0 || speed_m_s > 200.0) {
    throw std::invalid_argument("approach: speed must lie in (0, 200] m/s");
  }
  if (!std::isfinite(deceleration_m_s2) || deceleration_m_s2 <= 0.0 || deceleration_m_s2 > 10.0) {
    throw std::invalid_argument("approach: deceleration must lie in (0, 10] m/s2");
  }
}

Trajectory Trajectory::fixed(const EyePoint& eye) {
  Trajectory t;
  t.samples_.push_back({0.0, eye});
  return t;
}

Trajectory Trajectory::approach(const RunwayEnd& end, const ApproachPath& path) {
  path.validate();
  Trajectory t;
  t.end_ = end;
  t.path_ = path;
  // Along-track x from the threshold: the glide path meets the eye's touchdown height at
  // x_td = aim - h_eye / tan(γ).
  const double tan_g = std::tan(path.glide_slope_deg * kDeg);
  const double x_td = kAimingPointM - kEyeHeightOnGroundM / tan_g;
  t.touchdown_s_ = std::max(0.0, (x_td + path.from_m) / path.speed_m_s);
  // The roll-out stops on the runway: where the set deceleration would run past its far end
  // (less a margin), the eye brakes harder, v^2 / (2 d) over the runway left.
  const double runway_left = end.length.value() - kStopMarginM - std::max(x_td, 0.0);
  if (runway_left > 0.0) {
    t.path_.deceleration_m_s2 =
        std::max(path.deceleration_m_s2, path.speed_m_s * path.speed_m_s / (2.0 * runway_left));
  }
  t.duration_s_ = t.touchdown_s_ + path.speed_m_s / t.path_.deceleration_m_s2;
  return t;
}

EyePoint Trajectory::at(double t_s) const {
  if (end_) {
    const double tan_g = std::tan(path_.glide_slope_deg * kDeg);
    double x = 0.0, height = 0.0, pitch = 0.0;
    if (t_s <= touchdown_s_) {
      x = -path_.from_m + path_.speed_m_s * std::max(t_s, 0.0);
      height = std::max((kAimingPointM - x) * tan_g, kEyeHeightOnGroundM);
      pitch = -path_.glide_slope_deg;
    } else {
      const double x_td = -path_.from_m + path_.speed_m_s * touchdown_s_;
      const double tr = std::min(t_s - touchdown_s_, path_.speed_m_s / path_.deceleration_m_s2);
      x = x_td + path_.speed_m_s * tr - 0.5 * path_.deceleration_m_s2 * tr * tr;
      height = kEyeHeightOnGroundM;
    }
    const double h = end_->heading_deg * kDeg;
    EyePoint e;
    e.heading_deg = end_->heading_deg;
    e.pitch_deg = pitch;
    e.east_m = end_->threshold_east_m + x * std::sin(h);
    e.north_m = end_->threshold_north_m + x * std::cos(h);
    e.up_m = end_->elevation_m + height;
    return e;
  }
  if (samples_.size() == 1 || t_s <= samples_.front().t_s) return samples_.front().eye;
  if (t_s >= samples_.back().t_s) return samples_.back().eye;
  const auto it = std::upper_bound(samples_.begin(), samples_.end(), t_s,
                                   [](double t, const Sample& s) { return t < s.t_s; });
  const Sample& b = *it;
  const Sample& a = *(it - 1);
  const double u = (t_s - a.t_s) / (b.t_s - a.t_s);
  const auto lerp = [u](double p, double q) { return p + u * (q - p); };
  EyePoint e;
  e.east_m = lerp(a.eye.east_m, b.eye.east_m);
  e.north_m = lerp(a.eye.north_m, b.eye.north_m);
  e.up_m = lerp(a.eye.up_m, b.eye.up_m);
  e.heading_deg = lerp_heading(a.eye.heading_deg, b.eye.heading_deg, u);
  e.pitch_deg = lerp(a.eye.pitch_deg, b.eye.pitch_deg);
  e.roll_deg = lerp(a.eye.roll_deg, b.eye.roll_deg);
  return e;
}

Trajectory Trajectory::from_csv(const std::string& path) {
  return parse_csv(read_file(path, "trajectory"), path);
}

Trajectory Trajectory::parse_csv(const std::string& text, const std::string& name) {
  static constexpr const char* kHeader = "t_s,east_m,north_m,up_m,heading_deg,pitch_deg,roll_deg";
  Trajectory t;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string where = name + ":" + std::to_string(number) + ": ";
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      std::string compact;
      for (const char c : line) {
        if (c != ' ') compact += c;
      }
      if (compact != kHeader) {
        throw TimelineError(where + "the header must be " + std::string(kHeader));
      }
      header = true;
      continue;
    }
    std::vector<double> v;
    std::istringstream row(line);
    std::string cell;
    while (std::getline(row, cell, ',')) {
      try {
        std::size_t used = 0;
        const double x = std::stod(cell, &used);
        while (used < cell.size() && cell[used] == ' ') ++used;
        if (used != cell.size() || !std::isfinite(x)) throw std::invalid_argument(cell);
        v.push_back(x);
      } catch (const std::exception&) {
        throw TimelineError(where + "'" + cell + "' is not a finite number");
      }
    }
    if (v.size() != 7) {
      throw TimelineError(where + "expected 7 values (" + std::string(kHeader) + "), found " +
                          std::to_string(v.size()));
    }
    if (!t.samples_.empty() && !(v[0] > t.samples_.back().t_s)) {
      throw TimelineError(where + "t_s must increase from row to row");
    }
    if (std::fabs(v[5]) > 90.0) throw TimelineError(where + "pitch_deg outside -90..90");
    if (std::fabs(v[6]) > 180.0) throw TimelineError(where + "roll_deg outside -180..180");
    EyePoint e;
    e.east_m = v[1], e.north_m = v[2], e.up_m = v[3];
    e.heading_deg = v[4], e.pitch_deg = v[5], e.roll_deg = v[6];
    t.samples_.push_back({v[0], e});
  }
  if (t.samples_.empty()) throw TimelineError(name + ": no trajectory samples");
  t.duration_s_ = t.samples_.back().t_s;
  return t;
}

ConditionTimeline ConditionTimeline::load(const std::string& path) {
  return parse(read_file(path, "timeline"), path);
}

ConditionTimeline ConditionTimeline::parse(const std::string& text, const std::string& name) {
  toml::table doc;
  try {
    doc = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw TimelineError(name + ":" + std::to_string(e.source().begin.line) + ": " +
                        std::string(e.description()));
  }
  const auto line_of = [&](const toml::node& n) {
    return name + ":" + std::to_string(n.source().begin.line) + ": ";
  };
  const auto quantity = [&](const toml::node& n, const char* key, auto parse) {
    const auto* s = n.as_string();
    if (s == nullptr) throw TimelineError(line_of(n) + key + " must be a string with its unit");
    try {
      return parse(s->get());
    } catch (const UnitError& e) {
      throw TimelineError(line_of(n) + key + ": " + e.what());
    }
  };
  ConditionTimeline out;
  for (const auto& [key, node] : doc) {
    if (key == "duration") {
      out.duration_s = quantity(node, "duration", parse_duration_s);
    } else if (key != "keyframe") {
      throw TimelineError(line_of(node) + "unknown key '" + std::string(key.str()) +
                          "' (duration, [[keyframe]])");
    }
  }
  if (const toml::node* frames = doc.get("keyframe")) {
    const toml::array* arr = frames->as_array();
    if (arr == nullptr) throw TimelineError(line_of(*frames) + "keyframe must be [[keyframe]]");
    for (const toml::node& f : *arr) {
      const toml::table* t = f.as_table();
      if (t == nullptr) throw TimelineError(line_of(f) + "a keyframe must be a table");
      ConditionKey k;
      bool have_t = false;
      for (const auto& [key, node] : *t) {
        if (key == "t") {
          k.t_s = quantity(node, "t", parse_duration_s), have_t = true;
        } else if (key == "rvr") {
          k.rvr_m = quantity(node, "rvr", parse_length).value();
        } else if (key == "background") {
          k.background_cd_m2 = quantity(node, "background", parse_luminance).value();
        } else if (key == "step") {
          const auto v = node.value<std::int64_t>();
          if (!v || *v < 1 || *v > 5) throw TimelineError(line_of(node) + "step must be 1..5");
          k.light_step = static_cast<int>(*v);
        } else {
          throw TimelineError(line_of(node) + "unknown keyframe key '" + std::string(key.str()) +
                              "' (t, rvr, background, step)");
        }
      }
      if (!have_t) throw TimelineError(line_of(f) + "a keyframe needs t (e.g. t = \"10s\")");
      if (!out.keys.empty() && !(k.t_s > out.keys.back().t_s)) {
        throw TimelineError(line_of(f) + "keyframes must be in increasing t");
      }
      out.keys.push_back(k);
    }
  }
  return out;
}

namespace {

// Linear between the keyframes that give the value, held outside them.
template <class Get>
std::optional<double> interpolate(const std::vector<ConditionKey>& keys, double t, Get get) {
  const ConditionKey* before = nullptr;
  const ConditionKey* after = nullptr;
  for (const ConditionKey& k : keys) {
    if (!get(k)) continue;
    if (k.t_s <= t) before = &k;
    if (k.t_s >= t && after == nullptr) after = &k;
  }
  if (before == nullptr && after == nullptr) return std::nullopt;
  if (before == nullptr) return *get(*after);
  if (after == nullptr || after == before) return *get(*before);
  const double u = (t - before->t_s) / (after->t_s - before->t_s);
  return *get(*before) + u * (*get(*after) - *get(*before));
}

}  // namespace

std::optional<double> ConditionTimeline::rvr_m(double t) const {
  return interpolate(keys, t, [](const ConditionKey& k) { return k.rvr_m; });
}

std::optional<double> ConditionTimeline::background_cd_m2(double t) const {
  return interpolate(keys, t, [](const ConditionKey& k) { return k.background_cd_m2; });
}

std::optional<int> ConditionTimeline::light_step(double t) const {
  std::optional<int> step;
  for (const ConditionKey& k : keys) {
    if (k.t_s <= t && k.light_step) step = k.light_step;
  }
  return step;
}

}  // namespace caligo::host
