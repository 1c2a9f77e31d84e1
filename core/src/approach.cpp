#include "caligo/core/approach.hpp"

#include <cmath>
#include <sstream>

#include "caligo/core/atmosphere.hpp"
#include "caligo/core/toml_reader.hpp"

namespace caligo {
namespace {

using Reader = toml_support::Reader<AircraftError>;

BodyOffset read_offset(const Reader& in, const toml::table& doc, std::string_view key) {
  const toml::table* t = in.optional_table(doc, key);
  if (t == nullptr) {
    throw AircraftError(in.source() + ":1: the aircraft lacks its [" + std::string(key) +
                        "] table");
  }
  in.refuse_unknown_keys(*t, {"forward_m", "up_m"});
  return {in.number(*t, "forward_m", key), in.number(*t, "up_m", key)};
}

// The optical depth from the eye to a ground point `ahead` metres ahead of it.
double depth_to_ground(const Conditions& c, double eye_height, double ahead) {
  const double slant = std::hypot(ahead, eye_height);
  if (!c.fog) return c.extinction.sigma.value() * slant;
  return c.fog->optical_depth(Metres(eye_height), Metres(0.0), Metres(slant));
}

// The farthest `ahead` in [0, limit] at which `seen(ahead)` holds, `seen` true up to a point and
// false beyond it; -1 when it fails at 0. Bisection to 1e-9 m.
template <class F>
double last_seen(F&& seen, double limit) {
  if (!seen(0.0)) return -1.0;
  if (seen(limit)) return limit;
  double lo = 0.0, hi = limit;
  while (hi - lo > 1e-9) {
    const double mid = 0.5 * (lo + hi);
    (seen(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

void AircraftGeometry::validate() const {
  const auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(eye.forward_m) || !finite(eye.up_m) || std::fabs(eye.forward_m) > 100.0 ||
      eye.up_m <= 0.0 || eye.up_m > 30.0) {
    throw std::invalid_argument(
        "aircraft: the eye must lie within 100 m fore or aft of the main wheels and 0..30 m above");
  }
  if (!finite(glide_slope_antenna.forward_m) || !finite(glide_slope_antenna.up_m) ||
      std::fabs(glide_slope_antenna.forward_m) > 100.0 ||
      std::fabs(glide_slope_antenna.up_m) > 30.0) {
    throw std::invalid_argument(
        "aircraft: the glide-slope antenna must lie within 100 m fore or aft and 30 m of the main "
        "wheels' height");
  }
  if (!finite(approach_pitch_deg) || std::fabs(approach_pitch_deg) > 20.0) {
    throw std::invalid_argument("aircraft: the approach pitch must lie in -20..20 degrees");
  }
  if (!finite(cutoff_deg) || !(cutoff_deg > 0.0) || cutoff_deg >= 60.0) {
    throw std::invalid_argument("aircraft: the cut-off angle must lie in 0..60 degrees");
  }
}

AircraftGeometry parse_aircraft(std::string_view text, const std::string& source) {
  const Reader in(source);
  const toml::table doc = in.parse(text);
  in.refuse_unknown_keys(
      doc, {"format", "version", "name", "eye", "glide_slope_antenna", "approach", "cockpit"});
  in.require_header(doc, "caligo.aircraft");
  AircraftGeometry a;
  a.name = in.optional_string(doc, "name").value_or(source);
  a.eye = read_offset(in, doc, "eye");
  a.glide_slope_antenna = read_offset(in, doc, "glide_slope_antenna");
  if (const toml::table* t = in.optional_table(doc, "approach")) {
    in.refuse_unknown_keys(*t, {"pitch_deg"});
    a.approach_pitch_deg = in.number_in(*t, "pitch_deg", -20.0, 20.0, a.approach_pitch_deg);
  }
  const toml::table* cockpit = in.optional_table(doc, "cockpit");
  if (cockpit == nullptr) {
    throw AircraftError(source + ":1: the aircraft lacks its [cockpit] table (cutoff_deg)");
  }
  in.refuse_unknown_keys(*cockpit, {"cutoff_deg"});
  a.cutoff_deg = in.number(*cockpit, "cutoff_deg", "cockpit");
  try {
    a.validate();
  } catch (const std::invalid_argument& e) {
    throw AircraftError(source + ": " + e.what());
  }
  return a;
}

AircraftGeometry load_aircraft(const std::string& path) {
  return parse_aircraft(toml_support::read_text_file<AircraftError>(path, "aircraft file"), path);
}

std::string aircraft_toml(const AircraftGeometry& a) {
  std::ostringstream s;
  s.precision(17);
  s << "format = \"caligo.aircraft\"\nversion = 1\nname = " << toml::value<std::string>(a.name)
    << "\n\n[eye]\nforward_m = " << a.eye.forward_m << "\nup_m = " << a.eye.up_m
    << "\n\n[glide_slope_antenna]\nforward_m = " << a.glide_slope_antenna.forward_m
    << "\nup_m = " << a.glide_slope_antenna.up_m
    << "\n\n[approach]\npitch_deg = " << a.approach_pitch_deg
    << "\n\n[cockpit]\ncutoff_deg = " << a.cutoff_deg << "\n";
  return s.str();
}

ApproachPosition approach_position(const RunwayEnd& end, const AircraftGeometry& aircraft,
                                   Metres wheel_height, double glide_path_deg, double origin_m) {
  aircraft.validate();
  const double hw = wheel_height.value();
  if (!std::isfinite(hw) || !(hw > 0.0) || hw > 3000.0) {
    throw std::invalid_argument("approach: the wheel height must lie in 0..3000 m");
  }
  if (!std::isfinite(glide_path_deg) || !(glide_path_deg > 0.5) || glide_path_deg > 10.0) {
    throw std::invalid_argument("approach: the glide path must lie in 0.5..10 degrees");
  }
  if (!std::isfinite(origin_m) || std::fabs(origin_m) > 5000.0) {
    throw std::invalid_argument("approach: the glide path's origin must lie within 5 km");
  }
  const double theta = aircraft.approach_pitch_deg * kDeg;
  const auto turned = [&](const BodyOffset& o, double& along, double& up) {
    along = o.forward_m * std::cos(theta) - o.up_m * std::sin(theta);
    up = o.forward_m * std::sin(theta) + o.up_m * std::cos(theta);
  };
  double eye_along = 0.0, eye_up = 0.0, ant_along = 0.0, ant_up = 0.0;
  turned(aircraft.eye, eye_along, eye_up);
  turned(aircraft.glide_slope_antenna, ant_along, ant_up);
  ApproachPosition p;
  p.glide_path_deg = glide_path_deg;
  p.wheel_height_m = hw;
  p.antenna_height_m = hw + ant_up;
  if (!(p.antenna_height_m > 0.0)) {
    throw std::invalid_argument("approach: the glide-slope antenna would be below the runway");
  }
  // On the glide path: height = (origin − along) tan γ.
  p.antenna_along_m = origin_m - p.antenna_height_m / std::tan(glide_path_deg * kDeg);
  p.wheels_along_m = p.antenna_along_m - ant_along;
  p.eye_along_m = p.wheels_along_m + eye_along;
  p.eye_height_m = hw + eye_up;
  p.cutoff_depression_deg = aircraft.cutoff_deg - aircraft.approach_pitch_deg;
  if (!(p.cutoff_depression_deg > 0.0)) {
    throw std::invalid_argument(
        "approach: the cut-off line over the nose does not reach the ground (cut-off angle at or "
        "below the pitch)");
  }
  p.near_ahead_m = p.eye_height_m / std::tan(p.cutoff_depression_deg * kDeg);
  const double h = end.heading_deg * kDeg;
  p.eye.east_m = end.threshold_east_m + p.eye_along_m * std::sin(h);
  p.eye.north_m = end.threshold_north_m + p.eye_along_m * std::cos(h);
  p.eye.up_m = end.elevation_m + p.eye_height_m;
  p.eye.heading_deg = end.heading_deg;
  p.eye.pitch_deg = aircraft.approach_pitch_deg;
  return p;
}

VisualGroundSegment visual_ground_segment(const ApproachPosition& p, const Conditions& c,
                                          const InstrumentOptions& options) {
  const double z = p.eye_height_m;
  const double intensity = c.instrument_intensity.value(), et = c.extinction.threshold.value();
  const double tau_k = -std::log(options.contrast_threshold);
  const bool koschmieder = !(options.koschmieder_cutoff_enabled &&
                             c.background.value() < options.koschmieder_cutoff.value());
  const auto allard = [&](double ahead) {
    const double s2 = ahead * ahead + z * z;
    return intensity * std::exp(-depth_to_ground(c, z, ahead)) / s2 >= et;
  };
  const auto dark_object = [&](double ahead) { return depth_to_ground(c, z, ahead) <= tau_k; };
  // Nothing is seen past the range at which the light would be at threshold in clear air.
  const double limit = std::sqrt(intensity / et) + 1.0;
  const double a = last_seen(allard, limit);
  const double k = koschmieder ? last_seen(dark_object, limit) : -1.0;
  VisualGroundSegment s;
  s.near_ahead_m = p.near_ahead_m;
  s.far_ahead_m = std::max(0.0, std::max(a, k));
  s.far_law = k > a ? GoverningLaw::koschmieder : GoverningLaw::allard;
  s.near_along_m = p.eye_along_m + s.near_ahead_m;
  s.far_along_m = p.eye_along_m + s.far_ahead_m;
  s.far_slant_m = std::hypot(s.far_ahead_m, z);
  return s;
}

}  // namespace caligo
