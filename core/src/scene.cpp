#include "caligo/core/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <utility>

#include "caligo/core/toml_reader.hpp"
#include "caligo/core/view.hpp"

namespace caligo {
namespace {

constexpr double kFoot = kMetresPerFoot;

// The intensity-step circuits of the generated lighting, each on its own as towers run them
// (edge, threshold and end lights share one; docs/scene-format.md). The runway's five come first,
// in this order, in every generated scene; the airport's others are added when first used.
enum StepGroup : int {
  kEdgeGroup = 0,
  kApproachGroup = 1,
  kReilGroup = 2,
  kCentrelineGroup = 3,
  kTdzGroup = 4
};
const std::vector<std::string> kRunwayCircuits = {"edge", "approach", "reil", "centreline", "tdz"};

int circuit(Scene& scene, const std::string& name) {
  if (scene.step_groups.empty()) scene.step_groups = kRunwayCircuits;
  for (std::size_t i = 0; i < scene.step_groups.size(); ++i) {
    if (scene.step_groups[i] == name) return static_cast<int>(i);
  }
  scene.step_groups.push_back(name);
  return static_cast<int>(scene.step_groups.size() - 1);
}

// --- The palette the generator uses ---------------------------------------------------------
// Intensities, colours and beams: ICAO Annex 14 Vol. I (App. 1 colours, App. 2 isocandela
// diagrams) and EASA CS ADR-DSN where they give them; elsewhere caligo's own defaults, listed in
// docs/scene-format.md. All of them can be replaced by listing definitions in a scene file.

BeamPattern beam(double a1, double a2, double a3, double b1, double b2, double b3, double toe_in,
                 double elevation) {
  BeamPattern p;
  p.main_horizontal_deg = a1, p.half_horizontal_deg = a2, p.tenth_horizontal_deg = a3;
  p.main_vertical_deg = b1, p.half_vertical_deg = b2, p.tenth_vertical_deg = b3;
  p.toe_in_deg = toe_in;
  p.elevation_setting_deg = elevation;
  return p;
}

LightDefinition def(std::string name, double cd, double lens_m, SignalColour colour, BeamPattern b,
                    int significance, int group) {
  LightDefinition d;
  d.name = std::move(name);
  d.intensity = Candela(cd);
  d.lens_diameter = Metres(lens_m);
  d.signal = colour;
  d.colour = nominal_chromaticity(colour);
  d.beam = b;
  d.significance = significance;
  d.step_group = group;
  return d;
}

// Elevated bidirectional edge lights must also be seen from the runway itself at CAT IIIb RVR,
// 25-30° off their axis at 45 m: a wide horizontal main beam.
const BeamPattern kEdgeBeam = beam(32, 36, 40, 6, 8, 10, 3.5, 3.5);
const BeamPattern kCentrelineBeam = beam(5, 7, 8.5, 4.5, 6.5, 8.5, 0, 3.5);
const BeamPattern kTdzBeam = beam(5, 7, 8.5, 3.5, 6, 8.5, 4, 3.5);
const BeamPattern kThresholdBeam = beam(5.5, 7.5, 9, 4.5, 6, 8.5, 3.5, 3.5);
const BeamPattern kEndBeam = beam(6, 8.5, 10, 3.5, 5.5, 7.5, 0, 2.5);
const BeamPattern kApproachBeam = beam(10, 14, 15, 5.5, 6.5, 8.5, 0, 6);
const BeamPattern kSideRowBeam = beam(7, 11.5, 16.5, 5, 6, 8, 2, 6);
const BeamPattern kFlasherBeam = beam(15, 20, 30, 8, 12, 16, 0, 6);
const BeamPattern kReilBeam = beam(15, 20, 25, 10, 13, 16, -15, 10);
BeamPattern omnidirectional() {
  BeamPattern p;
  p.omnidirectional = true;
  return p;
}
// Taxiway centreline and hold-short lights: in-pavement, a wide horizontal spread.
const BeamPattern kTaxiwayBeam = beam(15, 20, 30, 5, 8, 12, 0, 4);
// PAPI: a wide horizontal beam (±10° main), its vertical spread about the unit's transition angle.
BeamPattern papi_beam(double transition_deg) {
  return beam(10, 15, 20, 3, 5, 7, 0, transition_deg);
}

std::uint32_t define(Scene& scene, LightDefinition d) {
  for (std::size_t i = 0; i < scene.definitions.size(); ++i) {
    if (scene.definitions[i].name == d.name) return static_cast<std::uint32_t>(i);
  }
  d.validate();
  scene.definitions.push_back(std::move(d));
  return static_cast<std::uint32_t>(scene.definitions.size() - 1);
}

// A landing end's frame: origin at the threshold centre, x along the landing direction, y to the
// left, z up. world = threshold + x·d + y·l with d = (sin h, cos h), l = (-cos h, sin h).
struct EndFrame {
  double e0, n0, z0, h_rad;
  [[nodiscard]] double east(double x, double y) const {
    return e0 + x * std::sin(h_rad) - y * std::cos(h_rad);
  }
  [[nodiscard]] double north(double x, double y) const {
    return n0 + x * std::cos(h_rad) + y * std::sin(h_rad);
  }
  // Azimuth of a beam pointing back toward the approach (-x), turned by `toe_in_deg` toward the
  // centreline (a light left of the centreline, y > 0, turns its beam to the right, -y).
  [[nodiscard]] double axis_toward_approach(double y, double toe_in_deg) const {
    const double side = y > 0 ? -1.0 : (y < 0 ? 1.0 : 0.0);
    const double bx = -std::cos(toe_in_deg * kDeg);
    const double by = side * std::sin(toe_in_deg * kDeg);
    const double de = bx * std::sin(h_rad) - by * std::cos(h_rad);
    const double dn = bx * std::cos(h_rad) + by * std::sin(h_rad);
    double az = std::atan2(de, dn) / kDeg;
    return az < 0 ? az + 360.0 : az;
  }
};

struct EndBuilder {
  Scene& scene;
  EndFrame frame;
  double half_width = 0.0;
  void light(std::uint32_t definition, LightKind kind, double x, double y, double z,
             double flash_phase_s = 0.0) {
    LightPoint p;
    p.id = static_cast<std::uint32_t>(scene.lights.size());
    p.definition = definition;
    p.kind = kind;
    p.east_m = frame.east(x, y);
    p.north_m = frame.north(x, y);
    p.up_m = frame.z0 + z;
    p.axis_azimuth_deg =
        frame.axis_toward_approach(y, scene.definitions[definition].beam.toe_in_deg);
    p.flash_phase_s = flash_phase_s;
    scene.lights.push_back(p);
  }
  // A barrette or bar: `count` lights across y from `y_first` in steps of `dy`.
  void bar(std::uint32_t definition, LightKind kind, double x, double y_first, double dy, int count,
           double z, double flash_phase_s = 0.0) {
    for (int i = 0; i < count; ++i) light(definition, kind, x, y_first + i * dy, z, flash_phase_s);
  }
};

LightDefinition flashing(LightDefinition d, double period_s, double on_s) {
  d.flash = FlashSequence{period_s, on_s, 0.0};
  return d;
}

// The pieces every approach system is built of, on one end: the centreline and crossbar
// definitions (made first, in that order), flashers and red bars as a system asks for them.
struct ApproachParts {
  EndBuilder& b;
  std::uint32_t centre, crossbar;
  static constexpr double z = 0.5;

  explicit ApproachParts(EndBuilder& builder)
      : b(builder),
        centre(define(b.scene, def("approach centreline white", 20000, 0.2, SignalColour::white,
                                   kApproachBeam, 5, kApproachGroup))),
        crossbar(define(b.scene, def("approach crossbar white", 20000, 0.2, SignalColour::white,
                                     kApproachBeam, 5, kApproachGroup))) {}
  [[nodiscard]] std::uint32_t red_bars(std::string name) const {
    return define(b.scene, def(std::move(name), 5000, 0.2, SignalColour::red, kSideRowBeam, 4,
                               kApproachGroup));
  }
  // Centreline barrettes: 5 lights, 1.03 m apart (FAA L-850 style), one per station.
  void centreline_stations(double from_ft, double to_ft, double step_ft) const {
    for (double ft = from_ft; ft <= to_ft + 1e-9; ft += step_ft) {
      b.bar(centre, LightKind::approach, -ft * kFoot, -2.06, 1.03, 5, z);
    }
  }
  // Sequenced flashers, firing from the outermost toward the threshold twice a second.
  void flashers(double from_ft, double to_ft, double step_ft) const {
    const std::uint32_t d =
        define(b.scene, flashing(def("approach sequenced flasher", 20000, 0.15, SignalColour::white,
                                     kFlasherBeam, 3, kApproachGroup),
                                 0.5, 0.02));
    const int n = static_cast<int>(std::lround((to_ft - from_ft) / step_ft)) + 1;
    for (int k = 0; k < n; ++k) {
      const double ft = to_ft - k * step_ft;
      b.light(d, LightKind::approach_flasher, -ft * kFoot, 0.0, z + 0.3, k * (0.5 / 30.0));
    }
  }
  // A crossbar of `per_side` lights each side, 1.5 m apart from 4.5 m out.
  void crossbar_at_m(double x_m, int per_side) const {
    b.bar(crossbar, LightKind::approach_crossbar, -x_m, 4.5, 1.5, per_side, z);
    b.bar(crossbar, LightKind::approach_crossbar, -x_m, -4.5, -1.5, per_side, z);
  }
  void crossbar_at(double ft, int per_side) const { crossbar_at_m(ft * kFoot, per_side); }
};

// ALSF-2: 2400 ft, CAT II/III.
void add_alsf2(const ApproachParts& p) {
  const std::uint32_t side = p.red_bars("approach side row red");
  p.centreline_stations(100, 2400, 100);
  for (double ft = 100; ft <= 900 + 1e-9; ft += 100) {  // side rows in line with the TDZ
    p.b.bar(side, LightKind::approach_side_row, -ft * kFoot, 9.0, 1.5, 3, p.z);
    p.b.bar(side, LightKind::approach_side_row, -ft * kFoot, -9.0, -1.5, 3, p.z);
  }
  // The 500 ft bar fills the gap between the centreline barrette and the side rows: 3 a side
  // (4.5-7.5 m) ends a spacing short of the side row's first light at 9 m.
  p.crossbar_at(500, 3);
  p.crossbar_at(1000, 8);
  p.flashers(1000, 2400, 100);
}

// ALSF-1 (2400 ft, CAT I) and SALS (ALSF-1's inner 1500 ft, without flashers).
void add_alsf1(const ApproachParts& p, ApproachSystem system) {
  const std::uint32_t terminating = p.red_bars("approach terminating bar red");
  p.centreline_stations(100, system == ApproachSystem::alsf1 ? 2400 : 1500, 100);
  p.b.bar(terminating, LightKind::approach_crossbar, -200 * kFoot, 3.5, 1.5, 3, p.z);
  p.b.bar(terminating, LightKind::approach_crossbar, -200 * kFoot, -3.5, -1.5, 3, p.z);
  p.crossbar_at(1000, 8);
  if (system == ApproachSystem::alsf1) p.flashers(1000, 2400, 100);
}

// The medium-intensity and simplified short systems: 1400 ft of barrettes every 200 ft and a
// 1000 ft bar; with sequenced flashers on the outer three stations (…F) or runway alignment
// indicator lights from 1600 to 2400 ft (…R).
void add_short_system(const ApproachParts& p, ApproachSystem system) {
  const bool medium = system == ApproachSystem::malsr || system == ApproachSystem::malsf ||
                      system == ApproachSystem::mals;
  p.centreline_stations(200, 1400, 200);
  p.crossbar_at(1000, medium ? 4 : 3);
  if (system == ApproachSystem::malsr || system == ApproachSystem::ssalr) {
    p.flashers(1600, 2400, 200);
  }
  if (system == ApproachSystem::malsf || system == ApproachSystem::ssalf) {
    p.flashers(1000, 1400, 200);
  }
}

// ODALS: five omnidirectional flashers on the centreline from 1500 ft in to 300 ft, 300 ft
// apart, then a pair beside the threshold 40 ft outside the edges, once a second.
void add_odals(const ApproachParts& p) {
  const std::uint32_t d =
      define(p.b.scene, flashing(def("ODALS flasher", 5000, 0.15, SignalColour::white,
                                     omnidirectional(), 3, kApproachGroup),
                                 1.0, 0.02));
  const double step_s = 1.0 / 30.0;
  for (int k = 0; k < 5; ++k) {
    p.b.light(d, LightKind::approach_flasher, -(1500.0 - 300.0 * k) * kFoot, 0.0, p.z, k * step_s);
  }
  const double y = p.b.half_width + 40.0 * kFoot;
  p.b.light(d, LightKind::approach_flasher, 0.0, y, p.z, 5 * step_s);
  p.b.light(d, LightKind::approach_flasher, 0.0, -y, p.z, 5 * step_s);
}

// ICAO CAT I (Annex 14 5.3.4.10-5.3.4.17): a centreline every 30 m to 900 m, distance coded by
// one, two and three sources over the inner, middle and outer 300 m; five crossbars 150 m apart
// widening outward (the 300 m bar 30 m long: 4.5 m + 7 x 1.5 m each side), the Calvert pattern.
// With `calvert2` the CAT II/III inner 300 m (Annex 14 5.3.5): barrettes on the centreline and
// red side-row barrettes of 3 every 30 m to 270 m, their inner lights 18 m apart.
void add_calvert(const ApproachParts& p, ApproachSystem system) {
  const bool inner_cat2 = system == ApproachSystem::calvert2;
  for (double x = 30.0; x <= 900.0 + 1e-9; x += 30.0) {
    if (inner_cat2 && x <= 300.0 + 1e-9) {
      p.b.bar(p.centre, LightKind::approach, -x, -2.06, 1.03, 5, p.z);  // CAT II/III barrettes
      continue;
    }
    const int sources = x <= 300.0 + 1e-9 ? 1 : (x <= 600.0 + 1e-9 ? 2 : 3);
    p.b.bar(p.centre, LightKind::approach, -x, -0.75 * (sources - 1), 1.5, sources, p.z);
  }
  const int per_side[5] = {4, 8, 10, 12, 14};
  for (int k = 0; k < 5; ++k) p.crossbar_at_m(150.0 * (k + 1), per_side[k]);
  if (!inner_cat2) return;
  const std::uint32_t side = p.red_bars("approach side row red");
  for (double x = 30.0; x <= 270.0 + 1e-9; x += 30.0) {
    p.b.bar(side, LightKind::approach_side_row, -x, 9.0, 1.5, 3, p.z);
    p.b.bar(side, LightKind::approach_side_row, -x, -9.0, -1.5, 3, p.z);
  }
}

void add_approach(EndBuilder& b, ApproachSystem system) {
  if (system == ApproachSystem::none) return;
  const ApproachParts p(b);
  switch (system) {
    case ApproachSystem::none:
      return;
    case ApproachSystem::alsf2:
      return add_alsf2(p);
    case ApproachSystem::alsf1:
    case ApproachSystem::sals:
      return add_alsf1(p, system);
    case ApproachSystem::malsr:
    case ApproachSystem::malsf:
    case ApproachSystem::mals:
    case ApproachSystem::ssalr:
    case ApproachSystem::ssalf:
      return add_short_system(p, system);
    case ApproachSystem::rail:  // runway alignment indicator lights alone
      return p.flashers(1600, 2400, 200);
    case ApproachSystem::odals:
      return add_odals(p);
    case ApproachSystem::calvert:
    case ApproachSystem::calvert2:
      return add_calvert(p, system);
  }
}

// A two-colour approach-slope unit (PAPI, VASI) as two lights at one place: white at and above
// its transition angle, red below it at kRedSectorShare of the white's intensity [C] (a red
// filter in front of the same lamp passes some 15–20 % of its white light).
constexpr double kRedSectorShare = 0.15;
void add_two_colour_unit(EndBuilder& b, const std::string& name, double cd, BeamPattern beam,
                         int significance, double transition_deg, LightKind kind, double x,
                         double y, double up) {
  LightDefinition white = def(name, cd, 0.2, SignalColour::white, beam, significance, kEdgeGroup);
  white.sector = ElevationSector{transition_deg, true, {}};
  LightDefinition red = def(name + " red sector", cd * kRedSectorShare, 0.2, SignalColour::red,
                            beam, significance, kEdgeGroup);
  red.sector = ElevationSector{transition_deg, false, {}};
  b.light(define(b.scene, std::move(white)), kind, x, y, up);
  b.light(define(b.scene, std::move(red)), kind, x, y, up);
}

// PAPI: four units 9 m apart across a bar at x, `inner_y` the unit nearest the runway and `out`
// (+1 left, -1 right) the way out from it; transition angles 30' and 10' either side of the
// glide path, the highest nearest the runway (FAA AC 150/5340-30: 3°30', 3°10', 2°50', 2°30'
// about 3°): on the path the two inner units show red and the two outer white.
void add_papi_units(EndBuilder& b, double x, double inner_y, double out, double glide_path_deg) {
  const double offsets[4] = {0.5, 10.0 / 60.0, -10.0 / 60.0, -0.5};
  for (int k = 0; k < 4; ++k) {
    const double transition = glide_path_deg + offsets[k];
    char name[48];
    std::snprintf(name, sizeof name, "PAPI unit %d", k + 1);
    std::string full = name;
    // The default 3° units keep their first names; others name their angle.
    if (std::fabs(glide_path_deg - 3.0) > 1e-9) {
      std::snprintf(name, sizeof name, " (%.2f deg path)", glide_path_deg);
      full += name;
    }
    add_two_colour_unit(b, full, 15000, papi_beam(transition), 9, transition, LightKind::papi, x,
                        inner_y + out * 9.0 * k, 0.5);
  }
}

void add_end(Scene& s, const RunwayDescription& r, const RunwayEndLighting& end, double heading_deg,
             double threshold_e, double threshold_n) {
  EndBuilder b{s, EndFrame{threshold_e, threshold_n, r.elevation.value(), heading_deg * kDeg},
               r.width.value() / 2.0};
  const double length = r.length.value(), half_width = r.width.value() / 2.0;
  // Along the runway from its physical end (p) and from the threshold (x = p - displaced).
  const double displaced = end.displaced_threshold.value();
  RunwayEnd info;
  info.designator = end.designator;
  info.threshold_east_m = threshold_e;
  info.threshold_north_m = threshold_n;
  info.elevation_m = r.elevation.value();
  info.heading_deg = heading_deg;
  info.length = r.length;
  info.width = r.width;
  info.displaced_threshold_m = displaced;

  // Runway edge: evenly along the whole runway at most 60 m apart (Annex 14 5.3.9.4 on
  // instrument runways), both ends lit, 1 m outside the edge, elevated 0.35 m; yellow over the
  // caution zone (the last 600 m or third, Annex 14 5.3.9.7), red toward the approach before a
  // displaced threshold (Annex 14 5.3.9.8).
  if (end.edge != EdgeLighting::none) {
    const double cd =
        end.edge == EdgeLighting::hirl ? 10000 : (end.edge == EdgeLighting::mirl ? 200 : 10);
    const std::string tag(to_string(end.edge));
    const std::uint32_t white = define(
        s, def(tag + " edge white", cd, 0.15, SignalColour::white, kEdgeBeam, 6, kEdgeGroup));
    const std::uint32_t yellow = define(s, def(tag + " edge yellow", 0.4 * cd, 0.15,
                                               SignalColour::yellow, kEdgeBeam, 6, kEdgeGroup));
    info.edge_definition = white;
    const int n = static_cast<int>(std::ceil(length / kEdgeLightSpacing.value() - 1e-9));
    const double caution = std::min(600.0, length / 3.0);
    for (int k = 0; k <= n; ++k) {
      const double p = length * k / n;
      std::uint32_t d = p > length - caution ? yellow : white;
      if (p < displaced - 1e-9) {
        d = define(s, def(tag + " edge red (displaced threshold)", 0.25 * cd, 0.15,
                          SignalColour::red, kEdgeBeam, 6, kEdgeGroup));
      }
      b.light(d, LightKind::edge, p - displaced, half_width + 1.0, 0.35);
      b.light(d, LightKind::edge, p - displaced, -(half_width + 1.0), 0.35);
    }
  }
  // Runway centreline: white, then alternating red and white from 900 m before the end, red over
  // the last 300 m (Annex 14 5.3.12). Red at a quarter of the white intensity.
  if (end.centreline_spacing) {
    const double spacing = end.centreline_spacing->value();
    const double cd = spacing < 20.0 ? 2500 : 5000;
    const std::string tag = spacing < 20.0 ? "centreline 15 m" : "centreline 30 m";
    const std::uint32_t white = define(
        s, def(tag + " white", cd, 0.2, SignalColour::white, kCentrelineBeam, 8, kCentrelineGroup));
    const std::uint32_t red = define(s, def(tag + " red", 0.25 * cd, 0.2, SignalColour::red,
                                            kCentrelineBeam, 8, kCentrelineGroup));
    int index = 0;
    for (double p = spacing / 2.0; p < length; p += spacing, ++index) {
      const double to_end = length - p;
      const bool is_red = to_end < 300.0 || (to_end < 900.0 && index % 2 == 1);
      b.light(is_red ? red : white, LightKind::centreline, p - displaced, 0.0, 0.02);
    }
  }
  // Touchdown zone: pairs of 3-light barrettes every 30 m over the first 900 m, the inner lights
  // 18 m apart, lights 1.5 m apart.
  if (end.touchdown_zone) {
    const std::uint32_t tdz =
        define(s, def("touchdown zone", 5000, 0.2, SignalColour::white, kTdzBeam, 7, kTdzGroup));
    for (double x = 30.0; x <= 900.0 + 1e-9 && x < length - displaced; x += 30.0) {
      b.bar(tdz, LightKind::tdz, x, 9.0, 1.5, 3, 0.02);
      b.bar(tdz, LightKind::tdz, x, -9.0, -1.5, 3, 0.02);
    }
  }
  // Threshold: green, across the full width at most 3 m apart (CAT II/III), 1 m before it.
  if (end.threshold_bar) {
    const std::uint32_t green = define(
        s, def("threshold green", 10000, 0.2, SignalColour::green, kThresholdBeam, 9, kEdgeGroup));
    const int n = static_cast<int>(std::ceil(2 * half_width / 3.0));
    b.bar(green, LightKind::threshold, -1.0, -half_width, 2 * half_width / n, n + 1, 0.05);
  }
  // Runway end: red, across the width at most 6 m apart, 1 m beyond the end, seen from the
  // runway by the landing aircraft.
  if (end.end_bar) {
    const std::uint32_t red =
        define(s, def("runway end red", 2500, 0.2, SignalColour::red, kEndBeam, 7, kEdgeGroup));
    const int n = static_cast<int>(std::ceil(2 * half_width / 6.0));
    b.bar(red, LightKind::end, length - displaced + 1.0, -half_width, 2 * half_width / n, n + 1,
          0.05);
  }
  // Runway end identifier lights: a synchronised pair of white strobes beside the threshold,
  // aimed 15° out toward the approach, or omnidirectional.
  if (end.reil != Reil::none) {
    const bool omni = end.reil == Reil::omnidirectional;
    const std::uint32_t reil = define(
        s, flashing(def(omni ? "REIL strobe omnidirectional" : "REIL strobe", 15000, 0.15,
                        SignalColour::white, omni ? omnidirectional() : kReilBeam, 3, kReilGroup),
                    0.5, 0.02));
    b.light(reil, LightKind::reil, 0.0, half_width + 12.0, 0.5);
    b.light(reil, LightKind::reil, 0.0, -(half_width + 12.0), 0.5);
  }
  // PAPI on the left, abeam the glide path's origin (kAimingPointM), the inner unit 15 m from
  // the runway edge.
  if (end.papi) add_papi_units(b, kAimingPointM, half_width + 15.0, 1.0, 3.0);
  add_approach(b, end.approach);
  s.runway_ends.push_back(std::move(info));
}

}  // namespace

std::optional<std::size_t> find_runway_end(const Scene& scene, std::string_view designator) {
  for (std::size_t i = 0; i < scene.runway_ends.size(); ++i) {
    if (scene.runway_ends[i].designator == designator) return i;
  }
  return std::nullopt;
}

namespace {
constexpr std::pair<ApproachSystem, std::string_view> kApproachNames[] = {
    {ApproachSystem::none, "none"},          {ApproachSystem::alsf2, "ALSF-2"},
    {ApproachSystem::alsf1, "ALSF-1"},       {ApproachSystem::malsr, "MALSR"},
    {ApproachSystem::ssalr, "SSALR"},        {ApproachSystem::ssalf, "SSALF"},
    {ApproachSystem::sals, "SALS"},          {ApproachSystem::malsf, "MALSF"},
    {ApproachSystem::mals, "MALS"},          {ApproachSystem::odals, "ODALS"},
    {ApproachSystem::rail, "RAIL"},          {ApproachSystem::calvert, "CALVERT"},
    {ApproachSystem::calvert2, "CALVERT-II"}};
constexpr std::pair<EdgeLighting, std::string_view> kEdgeNames[] = {{EdgeLighting::none, "none"},
                                                                    {EdgeLighting::hirl, "HIRL"},
                                                                    {EdgeLighting::mirl, "MIRL"},
                                                                    {EdgeLighting::lirl, "LIRL"}};

template <typename E, std::size_t N>
std::string_view name_of(const std::pair<E, std::string_view> (&names)[N], E e) {
  for (const auto& [value, name] : names) {
    if (value == e) return name;
  }
  return "?";
}

template <typename E, std::size_t N>
std::string names_of(const std::pair<E, std::string_view> (&names)[N]) {
  std::string all;
  for (const auto& [value, name] : names) all += (all.empty() ? "" : ", ") + std::string(name);
  return all;
}

template <typename E, std::size_t N>
E parse_name(const std::pair<E, std::string_view> (&names)[N], std::string_view text,
             std::string_view what) {
  for (const auto& [value, name] : names) {
    if (name == text) return value;
  }
  throw std::invalid_argument(std::string(what) + " '" + std::string(text) + "': expected " +
                              names_of(names));
}
}  // namespace

std::string_view to_string(ApproachSystem a) {
  return name_of(kApproachNames, a);
}
std::string_view to_string(EdgeLighting e) {
  return name_of(kEdgeNames, e);
}
std::string_view to_string(Reil r) {
  return r == Reil::none ? "none"
                         : (r == Reil::unidirectional ? "unidirectional" : "omnidirectional");
}
ApproachSystem parse_approach_system(std::string_view text) {
  return parse_name(kApproachNames, text, "approach lighting");
}
EdgeLighting parse_edge_lighting(std::string_view text) {
  return parse_name(kEdgeNames, text, "edge lighting");
}

void Scene::validate() const {
  for (const LightDefinition& d : definitions) d.validate();
  for (const LightPoint& p : lights) {
    if (p.definition >= definitions.size()) {
      throw std::invalid_argument("light " + std::to_string(p.id) + ": no definition " +
                                  std::to_string(p.definition));
    }
    if (!std::isfinite(p.east_m) || !std::isfinite(p.north_m) || !std::isfinite(p.up_m) ||
        std::fabs(p.east_m) > 1e6 || std::fabs(p.north_m) > 1e6 || std::fabs(p.up_m) > 1e5) {
      throw std::invalid_argument("light " + std::to_string(p.id) +
                                  ": position must be finite and within 1000 km");
    }
    if (!std::isfinite(p.axis_azimuth_deg) || !std::isfinite(p.flash_phase_s)) {
      throw std::invalid_argument("light " + std::to_string(p.id) +
                                  ": axis azimuth and flash phase must be finite");
    }
  }
}

void add_runway_lighting(Scene& scene, const RunwayDescription& r) {
  if (!(r.length.value() > 0 && r.length.value() <= 6000) ||
      !(r.width.value() > 0 && r.width.value() <= 100)) {
    throw std::invalid_argument("runway: length must lie in (0, 6000] m, width in (0, 100] m");
  }
  const double d1 = r.first.displaced_threshold.value(), d2 = r.second.displaced_threshold.value();
  if (!(d1 >= 0.0 && d2 >= 0.0 && d1 + d2 < r.length.value())) {
    throw std::invalid_argument(
        "runway: displaced thresholds must be >= 0 m and leave some runway between them");
  }
  circuit(scene, kRunwayCircuits[0]);
  const double h = r.heading_deg * kDeg;
  const double half = r.length.value() / 2.0;
  // The first end lies half a length back along the landing direction; each threshold its
  // displacement in from its end.
  add_end(scene, r, r.first, r.heading_deg, r.centre_east_m - (half - d1) * std::sin(h),
          r.centre_north_m - (half - d1) * std::cos(h));
  add_end(scene, r, r.second, std::fmod(r.heading_deg + 180.0, 360.0),
          r.centre_east_m + (half - d2) * std::sin(h),
          r.centre_north_m + (half - d2) * std::cos(h));
}

namespace {
// "(300 cdeg path)": a lighting object's glide path in its definitions' names, so objects with
// other paths get definitions of their own.
std::string path_label(double glide_path_deg) {
  return "(" + std::to_string(static_cast<int>(std::lround(glide_path_deg * 100))) + " cdeg path)";
}
}  // namespace

void add_lighting_object(Scene& scene, const LightingObject& o) {
  if (!std::isfinite(o.east_m) || !std::isfinite(o.north_m) || !std::isfinite(o.up_m) ||
      !std::isfinite(o.heading_deg) || !(o.glide_path_deg > 0.5 && o.glide_path_deg < 20.0)) {
    throw std::invalid_argument(
        "lighting object: position and heading must be finite, the glide path in (0.5, 20) deg");
  }
  circuit(scene, kRunwayCircuits[0]);
  // The object's own frame: x along the approach's heading, y to the left, as a runway end's.
  EndBuilder b{scene, EndFrame{o.east_m, o.north_m, o.up_m, o.heading_deg * kDeg}, 0.0};
  const double g = o.glide_path_deg;
  switch (o.type) {
    case LightingObject::Type::papi_left:  // the runway on the bar's right (-y)
      add_papi_units(b, 0.0, -13.5, 1.0, g);
      return;
    case LightingObject::Type::papi_right:  // the runway on the bar's left (+y)
      add_papi_units(b, 0.0, 13.5, -1.0, g);
      return;
    case LightingObject::Type::vasi: {
      // Two bars 700 ft apart about the point, 3 units abreast 1.5 m apart; the downwind bar's
      // transition half a degree below the path, the upwind bar's half a degree above (FAA AC
      // 150/5340-30's 2-bar VASI): on the path, white over red.
      for (int bar = 0; bar < 2; ++bar) {
        const double transition = g + (bar == 0 ? -0.5 : 0.5);
        const std::string name =
            std::string(bar == 0 ? "VASI downwind" : "VASI upwind") + " bar " + path_label(g);
        for (int unit = 0; unit < 3; ++unit) {
          add_two_colour_unit(b, name, 8000, papi_beam(transition), 8, transition, LightKind::vasi,
                              (bar == 0 ? -350.0 : 350.0) * kFoot, -1.5 + 1.5 * unit, 0.5);
        }
      }
      return;
    }
    case LightingObject::Type::tricolour_vasi: {
      // One projector unit aimed on the path: red below it, green on it, amber (aviation
      // yellow) above (FAA AIM 2-1-2). The green band half a degree either side of the path,
      // as the 2-bar VASI's transitions, and the three colours at one intensity [C]: no
      // published band width or colour ratio was found.
      const std::string name = "tri-colour VASI " + path_label(g);
      struct Colour {
        const char* what;
        SignalColour colour;
        ElevationSector sector;
      };
      const Colour colours[] = {
          {" red", SignalColour::red, {g - 0.5, false, {}}},
          {" green", SignalColour::green, {g - 0.5, true, g + 0.5}},
          {" amber", SignalColour::yellow, {g + 0.5, true, {}}},
      };
      for (const Colour& c : colours) {
        LightDefinition d = def(name + c.what, 2000, 0.15, c.colour, papi_beam(g), 8, kEdgeGroup);
        d.sector = c.sector;
        b.light(define(scene, std::move(d)), LightKind::vasi, 0.0, 0.0, 0.5);
      }
      return;
    }
    case LightingObject::Type::runway_guard: {
      // Elevated runway guard lights (Annex 14 5.3.23): two yellow lights 1 m apart flashing
      // alternately, each 50 times a minute, facing the aircraft that taxis on the heading.
      const std::uint32_t d = define(
          scene, flashing(def("runway guard yellow", 3000, 0.2, SignalColour::yellow,
                              beam(15, 20, 30, 5, 8, 12, 0, 3), 6, circuit(scene, "taxiway")),
                          1.2, 0.6));
      b.light(d, LightKind::runway_guard, 0.0, 0.5, 0.6, 0.0);
      b.light(d, LightKind::runway_guard, 0.0, -0.5, 0.6, 0.6);
      return;
    }
  }
}

void add_beacon(Scene& scene, BeaconType type, double east_m, double north_m, double up_m) {
  if (!std::isfinite(east_m) || !std::isfinite(north_m) || !std::isfinite(up_m)) {
    throw std::invalid_argument("beacon: position must be finite");
  }
  // A rotating beacon, 12 turns a minute, one flash of each of its colours a turn (FAA AC
  // 150/5345-12: 24-30 flashes a minute for land airports), on a mast 15 m high.
  constexpr double kTurnS = 5.0, kMastM = 15.0;
  struct Flash {
    SignalColour colour;
    double cd, phase_s;
  };
  std::vector<Flash> flashes;
  switch (type) {
    case BeaconType::land:
      flashes = {{SignalColour::white, 50000, 0.0}, {SignalColour::green, 15000, 2.5}};
      break;
    case BeaconType::seaplane:
      flashes = {{SignalColour::white, 50000, 0.0}, {SignalColour::yellow, 25000, 2.5}};
      break;
    case BeaconType::heliport:
      flashes = {{SignalColour::green, 15000, 0.0},
                 {SignalColour::yellow, 25000, kTurnS / 3.0},
                 {SignalColour::white, 50000, 2.0 * kTurnS / 3.0}};
      break;
    case BeaconType::military:  // two quick white flashes between the green ones
      flashes = {{SignalColour::white, 50000, 0.0},
                 {SignalColour::white, 50000, 0.4},
                 {SignalColour::green, 15000, 2.5}};
      break;
  }
  const int group = circuit(scene, "beacon");
  for (const Flash& f : flashes) {
    const std::uint32_t d =
        define(scene, flashing(def("beacon " + std::string(to_string(f.colour)), f.cd, 0.3,
                                   f.colour, omnidirectional(), 3, group),
                               kTurnS, 0.15));
    LightPoint p;
    p.id = static_cast<std::uint32_t>(scene.lights.size());
    p.definition = d;
    p.kind = LightKind::beacon;
    p.east_m = east_m, p.north_m = north_m, p.up_m = up_m + kMastM;
    p.flash_phase_s = f.phase_s;
    scene.lights.push_back(p);
  }
}

Metres taxiway_light_spacing(TaxiwayLights type) {
  switch (type) {
    case TaxiwayLights::edge:
    case TaxiwayLights::danger_edge:
      return Metres(60.0);  // Annex 14 5.3.22.3: at most 60 m
    case TaxiwayLights::hold_short:
    case TaxiwayLights::hold_short_pulsing:
      return Metres(3.0);  // in-pavement runway guard lights, Annex 14 5.3.23.4: 3 m
    default:
      return Metres(30.0);  // centreline, Annex 14 5.3.17.7: at most 30 m on straight sections
  }
}

void add_taxiway_lights(Scene& scene, TaxiwayLights type,
                        const std::vector<std::array<double, 3>>& polyline) {
  for (const auto& q : polyline) {
    if (!std::isfinite(q[0]) || !std::isfinite(q[1]) || !std::isfinite(q[2])) {
      throw std::invalid_argument("taxiway line: every point must be finite");
    }
  }
  if (polyline.size() < 2) return;
  const int group = circuit(scene, "taxiway");
  const auto make = [&](std::string name, double cd, SignalColour colour, BeamPattern b,
                        std::optional<double> pulse_period_s = std::nullopt) {
    LightDefinition d = def(std::move(name), cd, 0.1, colour, b, 2, group);
    if (pulse_period_s) d = flashing(d, *pulse_period_s, *pulse_period_s / 2.0);
    return define(scene, d);
  };
  const BeamPattern omni = omnidirectional();
  std::uint32_t first = 0, second = 0;
  bool both_ways = false;
  LightKind kind = LightKind::taxiway_centreline;
  switch (type) {
    case TaxiwayLights::centreline:
      first = second = make("taxiway centreline green", 50, SignalColour::green, kTaxiwayBeam);
      both_ways = true;
      break;
    case TaxiwayLights::centreline_one_way:
      first = second = make("taxiway centreline green", 50, SignalColour::green, kTaxiwayBeam);
      break;
    case TaxiwayLights::ils_critical:
      first = make("taxiway centreline green", 50, SignalColour::green, kTaxiwayBeam);
      second = make("taxiway centreline yellow", 50, SignalColour::yellow, kTaxiwayBeam);
      both_ways = true;
      break;
    case TaxiwayLights::lead_off_centreline:
      first = make("taxiway centreline green", 50, SignalColour::green, kTaxiwayBeam);
      second = make("taxiway centreline yellow", 50, SignalColour::yellow, kTaxiwayBeam);
      break;
    case TaxiwayLights::edge:
      first = second = make("taxiway edge blue", 2, SignalColour::blue, omni);
      kind = LightKind::taxiway_edge;
      break;
    case TaxiwayLights::danger_edge:
      first = second = make("taxiway edge red", 2, SignalColour::red, omni);
      kind = LightKind::taxiway_edge;
      break;
    case TaxiwayLights::hold_short:
      first = second = make("hold-short yellow", 200, SignalColour::yellow, kTaxiwayBeam);
      kind = LightKind::stop_bar;
      break;
    case TaxiwayLights::hold_short_pulsing:
      first = second =
          make("hold-short yellow pulsing", 200, SignalColour::yellow, kTaxiwayBeam, 1.2);
      kind = LightKind::stop_bar;
      break;
  }
  const double spacing = taxiway_light_spacing(type).value();
  const bool across = kind == LightKind::stop_bar;
  // Walk the polyline, a light every `spacing` of length from its start.
  double next = 0.0, walked = 0.0;
  int index = 0;
  for (std::size_t i = 0; i + 1 < polyline.size(); ++i) {
    const auto& a = polyline[i];
    const auto& c = polyline[i + 1];
    const double de = c[0] - a[0], dn = c[1] - a[1], du = c[2] - a[2];
    const double len = std::sqrt(de * de + dn * dn);
    if (len <= 0.0) continue;
    const double along = std::atan2(de, dn) / kDeg;  // direction of the line as drawn
    while (next <= walked + len + 1e-9) {
      const double t = std::clamp((next - walked) / len, 0.0, 1.0);
      // One-way lights face along the line (centrelines, seen by traffic coming the other way
      // along it) or across it to its left (hold-short lights, seen by traffic approaching).
      double axis = across ? along - 90.0 : along + 180.0;
      axis = std::fmod(axis + 720.0, 360.0);
      for (int way = 0; way < (both_ways ? 2 : 1); ++way) {
        LightPoint p;
        p.id = static_cast<std::uint32_t>(scene.lights.size());
        p.definition = index % 2 == 0 ? first : second;
        p.kind = kind;
        p.east_m = a[0] + t * de, p.north_m = a[1] + t * dn, p.up_m = a[2] + t * du + 0.02;
        p.axis_azimuth_deg = way == 0 ? axis : std::fmod(axis + 180.0, 360.0);
        scene.lights.push_back(p);
      }
      ++index;
      next += spacing;
    }
    walked += len;
  }
}

// --- Scene files --------------------------------------------------------------------------------

namespace {

using Reader = toml_support::Reader<SceneError>;

// `colour`: a signal colour's name (its nominal chromaticity, or `chromaticity = [x, y]`
// beside it), or a bare [x, y], whose signal colour is the Annex 14 region that holds it.
void read_colour(const Reader& in, const toml::table& t, LightDefinition& d) {
  const auto xy_of = [&](const toml::node& node, std::string_view key) {
    const toml::array* xy = node.as_array();
    if (xy == nullptr || xy->size() != 2 || !xy->get(0)->value<double>() ||
        !xy->get(1)->value<double>()) {
      in.fail(node, key, "must be [x, y], a CIE 1931 chromaticity");
    }
    return Chromaticity{*xy->get(0)->value<double>(), *xy->get(1)->value<double>()};
  };
  const toml::node* node = t.get("colour");
  const toml::node* chromaticity = t.get("chromaticity");
  if (node == nullptr) {
    if (chromaticity != nullptr) in.fail(*chromaticity, "chromaticity", "needs a colour beside it");
    return;
  }
  if (const auto name = node->value<std::string>()) {
    try {
      d.signal = parse_signal_colour(*name);
    } catch (const std::invalid_argument& e) {
      in.fail(*node, "colour", e.what());
    }
    d.colour = chromaticity != nullptr ? xy_of(*chromaticity, "chromaticity")
                                       : nominal_chromaticity(d.signal);
    if (!inside_annex14(d.signal, d.colour)) {
      in.fail(chromaticity != nullptr ? *chromaticity : *node, "chromaticity",
              "lies outside the ICAO Annex 14 (App. 1) boundaries of " + *name);
    }
    return;
  }
  if (node->as_array() == nullptr) {
    in.fail(*node, "colour",
            "must be white, variable_white, yellow, green, blue, red or [x, y] chromaticity");
  }
  if (chromaticity != nullptr) {
    in.fail(*chromaticity, "chromaticity", "goes with a colour name, not with colour = [x, y]");
  }
  d.colour = xy_of(*node, "colour");
  const std::optional<SignalColour> signal = classify_annex14(d.colour);
  if (!signal) {
    in.fail(*node, "colour",
            "lies inside no ICAO Annex 14 (App. 1) colour region: name one and give "
            "chromaticity = [x, y] inside it");
  }
  d.signal = *signal;
}

// [a, b] pairs of half-angles in degrees.
void read_pair(const Reader& in, const toml::table& t, std::string_view key, double& a, double& b) {
  const toml::node* node = t.get(key);
  if (node == nullptr) return;
  const toml::array* arr = node->as_array();
  if (arr == nullptr || arr->size() != 2 || !arr->get(0)->value<double>() ||
      !arr->get(1)->value<double>()) {
    in.fail(*node, key, "must be [horizontal, vertical] half-angles in degrees");
  }
  a = *arr->get(0)->value<double>();
  b = *arr->get(1)->value<double>();
}

LightDefinition read_definition(const Reader& in, const toml::table& t) {
  in.refuse_unknown_keys(t, {"name", "intensity_cd", "lens_diameter_m", "colour", "chromaticity",
                             "mode", "significance", "step_group", "beam", "flash", "sector"});
  LightDefinition d;
  d.name = in.string(t, "name", "[[definition]]");
  d.intensity = Candela(in.number(t, "intensity_cd", "[[definition]]"));
  d.lens_diameter = Metres(in.number_in(t, "lens_diameter_m", 1e-4, 10.0, 0.2));
  read_colour(in, t, d);
  if (const auto mode = in.optional_string(t, "mode")) {
    try {
      d.mode = parse_display_mode(*mode);
    } catch (const std::invalid_argument&) {
      in.fail(*t.get("mode"), "mode", "must be raster, calligraphic or either");
    }
  }
  d.significance = static_cast<int>(in.number_in(t, "significance", -1000, 1000, 5));
  d.step_group = static_cast<int>(in.number_in(t, "step_group", 0, 63, 0));
  if (const toml::table* b = in.optional_table(t, "beam")) {
    in.refuse_unknown_keys(*b, {"main_deg", "half_deg", "tenth_deg", "toe_in_deg", "elevation_deg",
                                "omnidirectional"});
    read_pair(in, *b, "main_deg", d.beam.main_horizontal_deg, d.beam.main_vertical_deg);
    read_pair(in, *b, "half_deg", d.beam.half_horizontal_deg, d.beam.half_vertical_deg);
    read_pair(in, *b, "tenth_deg", d.beam.tenth_horizontal_deg, d.beam.tenth_vertical_deg);
    d.beam.toe_in_deg = in.number_in(*b, "toe_in_deg", -45, 45, 0);
    d.beam.elevation_setting_deg = in.number_in(*b, "elevation_deg", -10, 45, 0);
    d.beam.omnidirectional = in.boolean(*b, "omnidirectional", false);
  }
  if (const toml::table* f = in.optional_table(t, "flash")) {
    in.refuse_unknown_keys(*f, {"period_s", "on_s", "phase_s"});
    d.flash = FlashSequence{in.number(*f, "period_s", "flash"), in.number(*f, "on_s", "flash"),
                            in.number_in(*f, "phase_s", -1e6, 1e6, 0.0)};
  }
  if (const toml::table* c = in.optional_table(t, "sector")) {
    in.refuse_unknown_keys(*c, {"elevation_deg", "shines", "up_to_deg"});
    ElevationSector sector;
    sector.elevation_deg = in.number_in(*c, "elevation_deg", -10, 45, 0);
    const std::string shines = in.optional_string(*c, "shines").value_or("above");
    if (shines != "above" && shines != "below") {
      in.fail(*c->get("shines"), "shines", "must be above or below");
    }
    sector.above = shines == "above";
    if (c->contains("up_to_deg")) {
      if (!sector.above) in.fail(*c->get("up_to_deg"), "up_to_deg", "needs shines = \"above\"");
      const double top = in.number_in(*c, "up_to_deg", -10, 45, 0);
      if (!(top > sector.elevation_deg)) {
        in.fail(*c->get("up_to_deg"), "up_to_deg", "must lie above elevation_deg");
      }
      sector.up_to_deg = top;
    }
    d.sector = sector;
  }
  try {
    d.validate();
  } catch (const std::invalid_argument& e) {
    throw SceneError(in.where(t, "name") + ": " + e.what());
  }
  return d;
}

RunwayEndLighting read_end(const Reader& in, const toml::table& t, std::string_view context) {
  in.refuse_unknown_keys(t, {"designator", "approach", "edge", "centreline", "touchdown_zone",
                             "threshold_bar", "end_bar", "reil", "papi", "displaced_threshold_m"});
  RunwayEndLighting e;
  e.designator = in.string(t, "designator", context);
  try {
    e.approach = parse_approach_system(in.optional_string(t, "approach").value_or("none"));
  } catch (const std::invalid_argument&) {
    in.fail(*t.get("approach"), "approach", "must be one of " + names_of(kApproachNames));
  }
  try {
    e.edge = parse_edge_lighting(in.optional_string(t, "edge").value_or("HIRL"));
  } catch (const std::invalid_argument&) {
    in.fail(*t.get("edge"), "edge", "must be one of " + names_of(kEdgeNames));
  }
  const std::string centreline = in.optional_string(t, "centreline").value_or("none");
  if (centreline == "15m")
    e.centreline_spacing = Metres(15.0);
  else if (centreline == "30m")
    e.centreline_spacing = Metres(30.0);
  else if (centreline != "none") {
    in.fail(*t.get("centreline"), "centreline", "must be \"15m\", \"30m\" or \"none\"");
  }
  e.touchdown_zone = in.boolean(t, "touchdown_zone", false);
  e.threshold_bar = in.boolean(t, "threshold_bar", true);
  e.end_bar = in.boolean(t, "end_bar", true);
  // reil = true (unidirectional) | false | "unidirectional" | "omnidirectional"
  if (const toml::node* reil = t.get("reil")) {
    if (const auto name = reil->value<std::string>()) {
      if (*name == "unidirectional")
        e.reil = Reil::unidirectional;
      else if (*name == "omnidirectional")
        e.reil = Reil::omnidirectional;
      else
        in.fail(*reil, "reil", "must be true, false, \"unidirectional\" or \"omnidirectional\"");
    } else {
      e.reil = in.boolean(t, "reil", false) ? Reil::unidirectional : Reil::none;
    }
  }
  e.papi = in.boolean(t, "papi", false);
  e.displaced_threshold = Metres(in.number_in(t, "displaced_threshold_m", 0, 3000, 0));
  return e;
}

}  // namespace

namespace {

// The scene's geodetic origin: `[origin]`, or `[reference]` (its first name, still read).
void read_origin(const Reader& in, const toml::table& doc, Scene& scene) {
  const toml::table* origin = in.optional_table(doc, "origin");
  if (const toml::table* ref = in.optional_table(doc, "reference")) {
    if (origin != nullptr) in.fail(*ref, "reference", "give [origin] or [reference], not both");
    origin = ref;
  }
  if (origin != nullptr) {
    in.refuse_unknown_keys(*origin, {"latitude_deg", "longitude_deg", "elevation_m"});
    scene.origin.latitude_deg = in.number_in(*origin, "latitude_deg", -90, 90, 0);
    scene.origin.longitude_deg = in.number_in(*origin, "longitude_deg", -180, 180, 0);
    scene.origin.elevation = Metres(in.number_in(*origin, "elevation_m", -1000, 10000, 0));
  }
}

// `[[runway]]`: each runway described, its lighting generated (core/scene.hpp).
void read_runways(const Reader& in, const toml::table& doc, Scene& scene) {
  in.each_table(doc, "runway", [&](const toml::table& t) {
    in.refuse_unknown_keys(t, {"centre_east_m", "centre_north_m", "heading_deg", "length_m",
                               "width_m", "elevation_m", "first", "second"});
    RunwayDescription r;
    r.centre_east_m = in.number_in(t, "centre_east_m", -1e6, 1e6, 0);
    r.centre_north_m = in.number_in(t, "centre_north_m", -1e6, 1e6, 0);
    r.heading_deg = in.number_in(t, "heading_deg", 0, 360, 0);
    if (!t.get("heading_deg")) in.fail_missing(t, "[[runway]]", "heading_deg");
    r.length = Metres(in.number_in(t, "length_m", 100, 6000, 3000));
    r.width = Metres(in.number_in(t, "width_m", 10, 100, 45));
    r.elevation = Metres(in.number_in(t, "elevation_m", -1000, 10000, 0));
    const toml::table* first = in.optional_table(t, "first");
    const toml::table* second = in.optional_table(t, "second");
    if (first == nullptr) in.fail_missing(t, "[[runway]]", "first");
    if (second == nullptr) in.fail_missing(t, "[[runway]]", "second");
    r.first = read_end(in, *first, "[runway.first]");
    r.second = read_end(in, *second, "[runway.second]");
    try {
      add_runway_lighting(scene, r);
    } catch (const std::invalid_argument& e) {
      in.fail(t, "[[runway]]", e.what());
    }
  });
}

// `circuits`: the step circuits' names by index, when the scene names its own (the generated
// runway's five come first, and stay so).
void read_circuits(const Reader& in, const toml::table& doc, Scene& scene) {
  if (const toml::node* node = doc.get("circuits")) {
    const toml::array* names = node->as_array();
    if (names == nullptr || names->empty() || names->size() > 64) {
      in.fail(*node, "circuits", "must be an array of 1 to 64 circuit names");
    }
    std::vector<std::string> listed;
    for (const toml::node& n : *names) {
      const auto name = n.value<std::string>();
      if (!name || name->empty())
        in.fail(*node, "circuits", "every circuit name is a non-empty string");
      if (std::find(listed.begin(), listed.end(), *name) != listed.end()) {
        in.fail(*node, "circuits", "names circuit '" + *name + "' twice");
      }
      listed.push_back(*name);
    }
    if (!scene.step_groups.empty() &&
        !std::equal(scene.step_groups.begin(), scene.step_groups.end(), listed.begin(),
                    listed.begin() + static_cast<std::ptrdiff_t>(
                                         std::min(listed.size(), scene.step_groups.size())))) {
      in.fail(*node, "circuits",
              "must begin with the generated runways' circuits (edge, approach, reil, centreline, "
              "tdz)");
    }
    if (listed.size() < scene.step_groups.size()) {
      in.fail(*node, "circuits", "must list at least the generated runways' circuits");
    }
    scene.step_groups = std::move(listed);
  }
}

// `[[definition]]`: the light definitions listed after the generated ones; every definition's
// index by its name (names are unique).
std::map<std::string, std::uint32_t> read_definitions(const Reader& in, const toml::table& doc,
                                                      Scene& scene) {
  std::map<std::string, std::uint32_t> by_name;
  for (std::size_t i = 0; i < scene.definitions.size(); ++i) {
    by_name[scene.definitions[i].name] = static_cast<std::uint32_t>(i);
  }
  in.each_table(doc, "definition", [&](const toml::table& t) {
    LightDefinition d = read_definition(in, t);
    if (by_name.count(d.name) != 0) in.fail(*t.get("name"), "name", "repeats a definition's name");
    by_name[d.name] = static_cast<std::uint32_t>(scene.definitions.size());
    scene.definitions.push_back(std::move(d));
  });
  return by_name;
}

// `[[light]]`: lights listed one by one, each naming its definition.
void read_lights(const Reader& in, const toml::table& doc,
                 const std::map<std::string, std::uint32_t>& by_name, Scene& scene) {
  in.each_table(doc, "light", [&](const toml::table& t) {
    in.refuse_unknown_keys(t, {"definition", "kind", "east_m", "north_m", "up_m",
                               "axis_azimuth_deg", "flash_phase_s"});
    LightPoint p;
    p.id = static_cast<std::uint32_t>(scene.lights.size());
    const std::string name = in.string(t, "definition", "[[light]]");
    const auto it = by_name.find(name);
    if (it == by_name.end()) in.fail(*t.get("definition"), "definition", "names no definition");
    p.definition = it->second;
    if (const auto kind = in.optional_string(t, "kind")) {
      try {
        p.kind = parse_light_kind(*kind);
      } catch (const std::invalid_argument& e) {
        in.fail(*t.get("kind"), "kind", e.what());
      }
    }
    p.east_m = in.number_in(t, "east_m", -1e6, 1e6, 0);
    p.north_m = in.number_in(t, "north_m", -1e6, 1e6, 0);
    p.up_m = in.number_in(t, "up_m", -1e4, 1e5, 0);
    p.axis_azimuth_deg = in.number_in(t, "axis_azimuth_deg", -360, 360, 0);
    p.flash_phase_s = in.number_in(t, "flash_phase_s", -1e6, 1e6, 0);
    if (!t.get("east_m") || !t.get("north_m")) in.fail_missing(t, "[[light]]", "east_m/north_m");
    scene.lights.push_back(p);
  });
}

// `[[runway_end]]`: runway ends listed (a scene whose lights are listed, `caligo scene import`'s):
// where the eye and the instrument find their runway.
void read_runway_ends(const Reader& in, const toml::table& doc,
                      const std::map<std::string, std::uint32_t>& by_name, Scene& scene) {
  in.each_table(doc, "runway_end", [&](const toml::table& t) {
    in.refuse_unknown_keys(
        t, {"designator", "threshold_east_m", "threshold_north_m", "elevation_m", "heading_deg",
            "length_m", "width_m", "displaced_threshold_m", "edge_definition"});
    RunwayEnd e;
    e.designator = in.string(t, "designator", "[[runway_end]]");
    if (find_runway_end(scene, e.designator)) {
      in.fail(*t.get("designator"), "designator", "repeats a runway end's designator");
    }
    if (!t.get("threshold_east_m") || !t.get("threshold_north_m") || !t.get("heading_deg")) {
      in.fail_missing(t, "[[runway_end]]", "threshold_east_m/threshold_north_m/heading_deg");
    }
    e.threshold_east_m = in.number_in(t, "threshold_east_m", -1e6, 1e6, 0);
    e.threshold_north_m = in.number_in(t, "threshold_north_m", -1e6, 1e6, 0);
    e.elevation_m = in.number_in(t, "elevation_m", -1e4, 1e5, 0);
    e.heading_deg = in.number_in(t, "heading_deg", 0, 360, 0);
    e.length = Metres(in.number_in(t, "length_m", 100, 6000, 3000));
    e.width = Metres(in.number_in(t, "width_m", 10, 100, 45));
    e.displaced_threshold_m = in.number_in(t, "displaced_threshold_m", 0, e.length.value() - 1, 0);
    if (const auto name = in.optional_string(t, "edge_definition")) {
      const auto it = by_name.find(*name);
      if (it == by_name.end())
        in.fail(*t.get("edge_definition"), "edge_definition", "names no definition");
      e.edge_definition = it->second;
    }
    scene.runway_ends.push_back(std::move(e));
  });
}

}  // namespace

Scene parse_scene(std::string_view toml_text, const std::string& source_name) {
  const Reader in(source_name);
  const toml::table doc = in.parse(toml_text);
  in.refuse_unknown_keys(doc, {"format", "version", "name", "origin", "reference", "circuits",
                               "runway", "definition", "light", "runway_end"});
  in.require_header(doc, "caligo.scene");
  Scene scene;
  scene.name = in.optional_string(doc, "name").value_or(source_name);
  read_origin(in, doc, scene);
  read_runways(in, doc, scene);
  read_circuits(in, doc, scene);
  if (scene.step_groups.empty()) scene.step_groups = kRunwayCircuits;
  const std::map<std::string, std::uint32_t> by_name = read_definitions(in, doc, scene);
  read_lights(in, doc, by_name, scene);
  read_runway_ends(in, doc, by_name, scene);
  if (scene.lights.empty()) throw SceneError(source_name + ": the scene has no lights");
  return scene;
}

Scene load_scene(const std::string& path) {
  return parse_scene(toml_support::read_text_file<SceneError>(path, "scene file"), path);
}

namespace {

// Shortest text that reads back to the same double (17 significant digits always do).
std::string exact(double v) {
  char buf[32];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string t = buf;
  // TOML floats need a digit after the point or an exponent; integers read as integers, which
  // the reader takes as numbers too.
  return t;
}

std::string toml_string(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x",
                    static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace

std::string write_scene_toml(const Scene& scene) {
  std::string o;
  o += "# caligo scene, every light listed (docs/scene-format.md)\n";
  o += "format = \"caligo.scene\"\nversion = 1\n";
  o += "name = " + toml_string(scene.name) + "\n";
  if (!scene.step_groups.empty()) {
    o += "circuits = [";
    for (std::size_t i = 0; i < scene.step_groups.size(); ++i) {
      o += (i ? ", " : "") + toml_string(scene.step_groups[i]);
    }
    o += "]\n";
  }
  o += "\n[origin]\nlatitude_deg = " + exact(scene.origin.latitude_deg) +
       "\nlongitude_deg = " + exact(scene.origin.longitude_deg) +
       "\nelevation_m = " + exact(scene.origin.elevation.value()) + "\n";
  for (const LightDefinition& d : scene.definitions) {
    const BeamPattern& b = d.beam;
    o += "\n[[definition]]\nname = " + toml_string(d.name) +
         "\nintensity_cd = " + exact(d.intensity.value()) +
         "\nlens_diameter_m = " + exact(d.lens_diameter.value()) +
         "\ncolour = " + toml_string(to_string(d.signal)) + "\nchromaticity = [" +
         exact(d.colour.x) + ", " + exact(d.colour.y) +
         "]\nmode = " + toml_string(to_string(d.mode)) +
         "\nsignificance = " + std::to_string(d.significance) +
         "\nstep_group = " + std::to_string(d.step_group) + "\nbeam = { main_deg = [" +
         exact(b.main_horizontal_deg) + ", " + exact(b.main_vertical_deg) + "], half_deg = [" +
         exact(b.half_horizontal_deg) + ", " + exact(b.half_vertical_deg) + "], tenth_deg = [" +
         exact(b.tenth_horizontal_deg) + ", " + exact(b.tenth_vertical_deg) +
         "], toe_in_deg = " + exact(b.toe_in_deg) +
         ", elevation_deg = " + exact(b.elevation_setting_deg) +
         ", omnidirectional = " + (b.omnidirectional ? "true" : "false") + " }\n";
    if (d.flash) {
      o += "flash = { period_s = " + exact(d.flash->period_s) + ", on_s = " + exact(d.flash->on_s) +
           ", phase_s = " + exact(d.flash->phase_s) + " }\n";
    }
    if (d.sector) {
      o += "sector = { elevation_deg = " + exact(d.sector->elevation_deg) +
           ", shines = " + (d.sector->above ? "\"above\"" : "\"below\"");
      if (d.sector->up_to_deg) o += ", up_to_deg = " + exact(*d.sector->up_to_deg);
      o += " }\n";
    }
  }
  for (const LightPoint& p : scene.lights) {
    o += "\n[[light]]\ndefinition = " + toml_string(scene.definitions.at(p.definition).name) +
         "\nkind = " + toml_string(to_string(p.kind)) + "\neast_m = " + exact(p.east_m) +
         "\nnorth_m = " + exact(p.north_m) + "\nup_m = " + exact(p.up_m) +
         "\naxis_azimuth_deg = " + exact(p.axis_azimuth_deg) +
         "\nflash_phase_s = " + exact(p.flash_phase_s) + "\n";
  }
  for (const RunwayEnd& e : scene.runway_ends) {
    o += "\n[[runway_end]]\ndesignator = " + toml_string(e.designator) +
         "\nthreshold_east_m = " + exact(e.threshold_east_m) +
         "\nthreshold_north_m = " + exact(e.threshold_north_m) +
         "\nelevation_m = " + exact(e.elevation_m) + "\nheading_deg = " + exact(e.heading_deg) +
         "\nlength_m = " + exact(e.length.value()) + "\nwidth_m = " + exact(e.width.value()) +
         "\ndisplaced_threshold_m = " + exact(e.displaced_threshold_m) + "\n";
    if (e.edge_definition) {
      o += "edge_definition = " + toml_string(scene.definitions.at(*e.edge_definition).name) + "\n";
    }
  }
  return o;
}

std::string_view default_scene_toml() {
  return R"(# caligo's embedded default airport: one CAT III runway.
format = "caligo.scene"
version = 1
name = "caligo default: CAT III runway 28/10, 3000 m x 45 m"

[origin]
latitude_deg = 47.45
longitude_deg = 8.56
elevation_m = 430

[[runway]]
heading_deg = 280.0
length_m = 3000
width_m = 45
elevation_m = 0

[runway.first]
designator = "28"
approach = "ALSF-2"
edge = "HIRL"
centreline = "15m"
touchdown_zone = true
threshold_bar = true
end_bar = true
reil = false
papi = true

[runway.second]
designator = "10"
approach = "MALSR"
edge = "HIRL"
centreline = "15m"
touchdown_zone = false
threshold_bar = true
end_bar = true
reil = true
)";
}

Scene default_scene() {
  return parse_scene(default_scene_toml(), "<default airport>");
}

}  // namespace caligo
