#include "caligo/core/lightpoint.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace caligo {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

bool in_open(double v, double lo, double hi) {
  return std::isfinite(v) && v > lo && v < hi;
}

}  // namespace

void BeamPattern::validate() const {
  require(in_open(main_horizontal_deg, 0, 89) && in_open(half_horizontal_deg, 0, 89) &&
              in_open(tenth_horizontal_deg, 0, 89),
          "beam: horizontal half-angles must lie in (0, 89) degrees");
  require(in_open(main_vertical_deg, 0, 89) && in_open(half_vertical_deg, 0, 89) &&
              in_open(tenth_vertical_deg, 0, 89),
          "beam: vertical half-angles must lie in (0, 89) degrees");
  require(main_horizontal_deg < half_horizontal_deg && half_horizontal_deg < tenth_horizontal_deg,
          "beam: horizontal half-angles must grow from the main beam to the 50 % and 10 % curves");
  require(main_vertical_deg < half_vertical_deg && half_vertical_deg < tenth_vertical_deg,
          "beam: vertical half-angles must grow from the main beam to the 50 % and 10 % curves");
  require(std::isfinite(toe_in_deg) && std::fabs(toe_in_deg) <= 45.0,
          "beam: toe-in must lie within ±45 degrees");
  require(std::isfinite(elevation_setting_deg) && elevation_setting_deg >= -10.0 &&
              elevation_setting_deg <= 45.0,
          "beam: elevation setting must lie in -10..45 degrees");
}

// Along the ray from the axis through (x, y) in the tangent plane, each curve k lies where
// t² = t_k² = t²/s_k, with t = |(x, y)| and s_k = ρ_k² = (x/A_k)² + (y/B_k)². The intensity is
// piecewise linear in t² through (t1², 1), (t2², 0.5), (t3², 0.1), (t3² + (t3² - t2²), 0). In
// terms of the s's alone (t cancels), the parameter of each piece is
//   (t² - t1²)/(t2² - t1²) = s2(s1 - 1)/(s1 - s2),   (t² - t2²)/(t3² - t2²) = s3(s2 - 1)/(s2 - s3),
//   (t4² - t²)/(t4² - t3²) = (2s2 - s3 - s2s3)/(s2 - s3),
// with s1 > s2 > s3 for nested curves: no square roots, which the scheduler's vectorised kernel
// (the same expressions in single precision) needs to be fast.
double BeamPattern::fraction(double forward, double right, double up) const {
  if (omnidirectional) return 1.0;
  if (!(forward > 0.0)) return 0.0;
  const double x = right / forward;                  // tan of the horizontal angle
  const double y = up / std::hypot(forward, right);  // tan of the vertical angle
  const auto s = [&](double a_deg, double b_deg) {
    const double u = x / std::tan(a_deg * kDeg), v = y / std::tan(b_deg * kDeg);
    return u * u + v * v;
  };
  const double s1 = s(main_horizontal_deg, main_vertical_deg);
  if (s1 <= 1.0) return 1.0;
  const double s2 = s(half_horizontal_deg, half_vertical_deg);
  const double s3 = s(tenth_horizontal_deg, tenth_vertical_deg);
  if (s2 <= 1.0) return 1.0 - 0.5 * s2 * (s1 - 1.0) / (s1 - s2);
  if (s3 <= 1.0) return 0.5 - 0.4 * s3 * (s2 - 1.0) / (s2 - s3);
  return 0.1 * std::max(2.0 * s2 - s3 - s2 * s3, 0.0) / (s2 - s3);
}

double BeamPattern::fraction_at_angles(double horizontal_deg, double vertical_deg) const {
  // Direction with the given azimuth and elevation from the axis.
  const double h = horizontal_deg * kDeg, v = vertical_deg * kDeg;
  return fraction(std::cos(v) * std::cos(h), std::cos(v) * std::sin(h), std::sin(v));
}

void ElevationSector::validate() const {
  require(std::isfinite(elevation_deg) && elevation_deg >= -10.0 && elevation_deg <= 45.0,
          "sector: elevation must lie in -10..45 degrees");
  if (up_to_deg) {
    require(above, "sector: a band (up_to_deg) shines above its elevation");
    require(std::isfinite(*up_to_deg) && *up_to_deg > elevation_deg && *up_to_deg <= 45.0,
            "sector: up_to_deg must lie above the elevation, at most 45 degrees");
  }
}

bool ElevationSector::shines_toward(double horizontal, double up) const {
  // up / horizontal >= tan(elevation), multiplied through by horizontal >= 0 (straight up is
  // above every angle).
  const bool at_or_above = up >= std::tan(elevation_deg * kDeg) * horizontal;
  if (up_to_deg && at_or_above) return up < std::tan(*up_to_deg * kDeg) * horizontal;
  return at_or_above == above;
}

void FlashSequence::validate() const {
  require(std::isfinite(period_s) && period_s > 0.0 && period_s <= 3600.0,
          "flash: period must lie in (0, 3600] s");
  require(std::isfinite(on_s) && on_s > 0.0 && on_s <= period_s,
          "flash: on-time must lie in (0, period]");
  require(std::isfinite(phase_s), "flash: phase must be finite");
}

bool FlashSequence::on_during(double t_s, double frame_s, double extra_phase_s) const {
  // Position of the frame start within the period; the flash [0, on) of this or the next
  // period overlaps [u, u + frame).
  double u = std::fmod(t_s - phase_s - extra_phase_s, period_s);
  if (u < 0.0) u += period_s;
  return u < on_s || u + frame_s > period_s;
}

std::string_view to_string(DisplayMode m) {
  switch (m) {
    case DisplayMode::raster:
      return "raster";
    case DisplayMode::calligraphic:
      return "calligraphic";
    case DisplayMode::either:
      return "either";
  }
  return "?";
}

DisplayMode parse_display_mode(std::string_view text) {
  if (text == "raster") return DisplayMode::raster;
  if (text == "calligraphic") return DisplayMode::calligraphic;
  if (text == "either") return DisplayMode::either;
  throw std::invalid_argument("display mode '" + std::string(text) +
                              "': expected raster, calligraphic or either");
}

namespace {
constexpr std::string_view kKindNames[kLightKindCount] = {"edge",
                                                          "centreline",
                                                          "approach",
                                                          "approach_side_row",
                                                          "approach_crossbar",
                                                          "approach_flasher",
                                                          "tdz",
                                                          "threshold",
                                                          "end",
                                                          "reil",
                                                          "papi",
                                                          "vasi",
                                                          "taxiway_edge",
                                                          "taxiway_centreline",
                                                          "stop_bar",
                                                          "runway_guard",
                                                          "beacon",
                                                          "other"};
}

std::string_view to_string(LightKind k) {
  return kKindNames[static_cast<int>(k)];
}

LightKind parse_light_kind(std::string_view text) {
  for (int i = 0; i < kLightKindCount; ++i) {
    if (kKindNames[i] == text) return static_cast<LightKind>(i);
  }
  throw std::invalid_argument("light kind '" + std::string(text) +
                              "': expected edge, centreline, approach, approach_side_row, "
                              "approach_crossbar, approach_flasher, tdz, threshold, end, reil, "
                              "papi, vasi, taxiway_edge, taxiway_centreline, stop_bar, "
                              "runway_guard, beacon or other");
}

void LightDefinition::validate() const {
  const std::string who = "light definition '" + name + "': ";
  require(std::isfinite(intensity.value()) && intensity.value() > 0.0 && intensity.value() <= 1e7,
          who + "intensity must lie in (0, 1e7] cd");
  require(std::isfinite(lens_diameter.value()) && lens_diameter.value() > 0.0 &&
              lens_diameter.value() <= 10.0,
          who + "lens diameter must lie in (0, 10] m");
  require(std::isfinite(colour.x) && std::isfinite(colour.y) && colour.x > 0 && colour.y > 0 &&
              colour.x + colour.y <= 1.0,
          who + "chromaticity must have x > 0, y > 0, x + y <= 1");
  require(inside_annex14(signal, colour),
          who + "chromaticity (" + std::to_string(colour.x) + ", " + std::to_string(colour.y) +
              ") lies outside the ICAO Annex 14 (App. 1) boundaries of " +
              std::string(to_string(signal)));
  require(step_group >= 0 && step_group < 64, who + "step group must lie in 0..63");
  try {
    beam.validate();
    if (flash) flash->validate();
    if (sector) sector->validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(who + e.what());
  }
}

}  // namespace caligo
