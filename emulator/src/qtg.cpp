#include "caligo/emulator/qtg.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "caligo/emulator/report.hpp"

namespace caligo::emulator {
namespace {

// Along the landing direction from the threshold, and to its right.
struct RunwayFrame {
  double east, north, up, s, c;
  explicit RunwayFrame(const RunwayEnd& e)
      : east(e.threshold_east_m),
        north(e.threshold_north_m),
        up(e.elevation_m),
        s(std::sin(e.heading_deg * kDeg)),
        c(std::cos(e.heading_deg * kDeg)) {}
  [[nodiscard]] double along(double x, double y) const { return (x - east) * s + (y - north) * c; }
  [[nodiscard]] double right(double x, double y) const { return (x - east) * c - (y - north) * s; }
};

std::size_t mode_index(DrawMode m) {
  for (std::size_t k = 0; k < kQtgModeCount; ++k) {
    if (kQtgModes[k] == m) return k;
  }
  throw std::invalid_argument("qtg: split mode is not reported");
}

}  // namespace

Channel cockpit_channel(const Channel& display_channel, const AircraftGeometry& aircraft) {
  aircraft.validate();
  Channel c = display_channel;
  c.name = "cockpit";
  c.yaw_offset_deg = 0.0;
  // The eye's pitch is the body's; the channel's lower edge on the cut-off line below it.
  c.pitch_offset_deg = c.vertical_fov_deg / 2.0 - aircraft.cutoff_deg;
  c.validate();
  return c;
}

VgsResult run_vgs(const HybridEmulator& emulator, const Scene& scene, const Conditions& conditions,
                  const ApproachPosition& position, const InstrumentOptions& instrument,
                  VgsOptions options) {
  if (!(options.far_tolerance > 0.0) || !std::isfinite(options.far_tolerance)) {
    throw std::invalid_argument("qtg vgs: the far-end tolerance must be > 0");
  }
  if (scene.runway_ends.empty()) throw std::invalid_argument("qtg vgs: the scene has no runway");
  const RunwayFrame rf(scene.runway_ends.at(conditions.runway_end));
  VgsResult r;
  r.position = position;
  r.segment = visual_ground_segment(position, conditions, instrument);
  r.far_tolerance_m = options.far_tolerance * std::max(r.segment.length_m(), 0.0);
  const double near = r.segment.near_ahead_m, far = r.segment.far_ahead_m;
  const double near_half = near + 0.5 * (far - near);

  // Every mode's measurements, by light id.
  std::map<std::uint32_t, std::array<const LightMeasurement*, kQtgModeCount>> measured;
  for (const DrawMode m : kQtgModes) {
    VgsModeResult& mr = r.modes[mode_index(m)];
    mr.mode = m;
    mr.verification =
        verify_mode(emulator.emulate(conditions, position.eye, m), emulator.threshold());
  }
  for (std::size_t k = 0; k < kQtgModeCount; ++k) {
    for (const LightMeasurement& l : r.modes[k].verification.lights) measured[l.id][k] = &l;
  }
  const auto ahead_of = [&](const LightPoint& p) {
    return rf.along(p.east_m, p.north_m) - position.eye_along_m;
  };
  for (const LightPoint& p : scene.lights) {
    const double ahead = ahead_of(p);
    const bool in_segment = ahead >= near && ahead <= far;
    const auto it = measured.find(p.id);
    bool seen_any = false;
    if (it != measured.end()) {
      for (const LightMeasurement* m : it->second) seen_any = seen_any || (m != nullptr && m->seen);
    }
    if (!in_segment && !seen_any) continue;
    VgsLight v;
    v.id = p.id;
    v.kind = p.kind;
    v.ahead_m = ahead;
    v.lateral_m = rf.right(p.east_m, p.north_m);
    v.height_m = p.up_m - rf.up;
    v.in_segment = in_segment;
    if (it != measured.end()) {
      for (std::size_t k = 0; k < kQtgModeCount; ++k) {
        const LightMeasurement* m = it->second[k];
        if (m == nullptr) continue;
        v.visibility = m->visibility;  // the scheduler's, the same in every mode
        v.seen[k] = m->seen;
      }
    }
    v.computed_visible = v.visibility >= 1.0;
    r.lights.push_back(v);
  }
  std::sort(r.lights.begin(), r.lights.end(), [](const VgsLight& a, const VgsLight& b) {
    return a.ahead_m != b.ahead_m ? a.ahead_m < b.ahead_m : a.id < b.id;
  });
  for (const VgsLight& v : r.lights) {
    if (!v.in_segment) continue;
    ++r.lights_in_segment;
    if (v.computed_visible) ++r.computed_visible_in_segment;
  }
  r.pass = true;
  for (std::size_t k = 0; k < kQtgModeCount; ++k) {
    VgsModeResult& mr = r.modes[k];
    for (const VgsLight& v : r.lights) {
      if (v.seen[k] && v.ahead_m >= near)
        mr.far_end_seen_m = std::max(mr.far_end_seen_m, v.ahead_m);
      if (!v.in_segment) continue;
      if (v.seen[k]) ++mr.lights_seen_in_segment;
      if (v.computed_visible && v.ahead_m <= near_half) {
        ++mr.near_end_lights;
        if (v.seen[k]) ++mr.near_end_seen;
      }
    }
    mr.near_pass = mr.near_end_lights > 0 && mr.near_end_seen == mr.near_end_lights;
    mr.far_pass =
        r.segment.length_m() > 0.0 && std::fabs(mr.far_end_seen_m - far) <= r.far_tolerance_m;
    mr.pass = mr.near_pass && mr.far_pass;
    r.pass = r.pass && mr.pass;
  }
  return r;
}

std::string vgs_report_html(const VgsResult& r, const std::string& title) {
  const ApproachPosition& p = r.position;
  const VisualGroundSegment& g = r.segment;
  const double tan_gp = std::tan(p.glide_path_deg * kDeg);
  const double antenna_ahead = p.antenna_along_m - p.eye_along_m;
  const double origin_ahead = antenna_ahead + p.antenna_height_m / tan_gp;
  const double x0 = -0.1 * std::max(g.far_ahead_m, 1.0);
  const double x1 = 1.25 * std::max({g.far_ahead_m, origin_ahead, 1.0});
  const double top = 1.3 * p.eye_height_m;
  const double w = 960, plot_h = 300, rows = 70, left = 20, ground_y = 20 + plot_h;
  const auto X = [&](double ahead) { return left + (ahead - x0) / (x1 - x0) * (w - 2 * left); };
  const auto Y = [&](double height) { return ground_y - height / top * plot_h; };
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  s << "<!doctype html><html><head><meta charset=\"utf-8\"><title>" << html_escape(title)
    << "</title><style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}"
       "td,th{border:1px solid #999;padding:3px 8px;text-align:right}</style></head><body><h1>"
    << html_escape(title)
    << "</h1>\n<p>Side view along the runway centreline, distances ahead of the "
       "pilot's eye (heights exaggerated).</p>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
       "width=\""
    << w << "\" height=\"" << ground_y + rows + 30 << "\">\n";
  // The ground, the threshold, the glide slope, the cut-off line, the line to the far end.
  s << "<line x1=\"" << X(x0) << "\" y1=\"" << Y(0) << "\" x2=\"" << X(x1) << "\" y2=\"" << Y(0)
    << "\" stroke=\"#444\"/>\n";
  s << "<line x1=\"" << X(-p.eye_along_m) << "\" y1=\"" << Y(0) - 6 << "\" x2=\""
    << X(-p.eye_along_m) << "\" y2=\"" << Y(0) + 6
    << "\" stroke=\"#000\" stroke-width=\"3\"/><text x=\"" << X(-p.eye_along_m) + 4 << "\" y=\""
    << Y(0) - 8 << "\" font-size=\"11\">threshold</text>\n";
  s << "<line x1=\"" << X(x0) << "\" y1=\"" << Y((origin_ahead - x0) * tan_gp) << "\" x2=\""
    << X(origin_ahead) << "\" y2=\"" << Y(0)
    << "\" stroke=\"#36c\" stroke-dasharray=\"6 3\"/><text x=\"" << X(x0) + 4 << "\" y=\""
    << Y((origin_ahead - x0) * tan_gp) - 4 << "\" font-size=\"11\" fill=\"#36c\">glide slope "
    << p.glide_path_deg << "&#176;</text>\n";
  s << "<line x1=\"" << X(0) << "\" y1=\"" << Y(p.eye_height_m) << "\" x2=\"" << X(g.near_ahead_m)
    << "\" y2=\"" << Y(0) << "\" stroke=\"#c60\"/><text x=\"" << X(g.near_ahead_m) + 4 << "\" y=\""
    << Y(0) - 20 << "\" font-size=\"11\" fill=\"#c60\">cut-off " << p.cutoff_depression_deg
    << "&#176;</text>\n";
  s << "<line x1=\"" << X(0) << "\" y1=\"" << Y(p.eye_height_m) << "\" x2=\"" << X(g.far_ahead_m)
    << "\" y2=\"" << Y(0) << "\" stroke=\"#090\" stroke-dasharray=\"2 3\"/>\n";
  s << "<rect x=\"" << X(g.near_ahead_m) << "\" y=\"" << Y(0) - 3 << "\" width=\""
    << X(g.far_ahead_m) - X(g.near_ahead_m) << "\" height=\"6\" fill=\"#090\" opacity=\"0.5\"/>"
    << "<text x=\"" << X(g.far_ahead_m) + 4 << "\" y=\"" << Y(0) - 8
    << "\" font-size=\"11\" fill=\"#090\">VGS " << g.near_ahead_m << "&#8211;" << g.far_ahead_m
    << " m</text>\n";
  s << "<circle cx=\"" << X(0) << "\" cy=\"" << Y(p.eye_height_m) << "\" r=\"4\" fill=\"#000\"/>"
    << "<text x=\"" << X(0) + 6 << "\" y=\"" << Y(p.eye_height_m) - 6 << "\" font-size=\"11\">eye "
    << p.eye_height_m << " m</text>\n";
  // One row of lights per mode: filled seen, hollow not; green where the model shows it.
  for (std::size_t k = 0; k < kQtgModeCount; ++k) {
    const double y = ground_y + 16 + 20.0 * static_cast<double>(k);
    s << "<text x=\"" << X(x0) << "\" y=\"" << y + 4 << "\" font-size=\"11\">"
      << to_string(kQtgModes[k]) << "</text>\n";
    for (const VgsLight& l : r.lights) {
      if (l.ahead_m < x0 || l.ahead_m > x1) continue;
      const char* colour = l.computed_visible ? "#090" : "#999";
      s << "<circle cx=\"" << X(l.ahead_m) << "\" cy=\"" << y << "\" r=\"3\" stroke=\"" << colour
        << "\" fill=\"" << (l.seen[k] ? colour : "none") << "\"/>";
    }
    s << "\n";
  }
  s << "</svg>\n<p>Filled: seen on the emulated display; hollow: not seen; green: visible in the "
       "model world (V &#8805; 1).</p>\n<table><tr><th>mode</th><th>lights seen in segment</th>"
       "<th>near end seen</th><th>far end seen (m)</th><th>computed far end (m)</th>"
       "<th>tolerance (m)</th><th>pass</th></tr>\n";
  for (const VgsModeResult& m : r.modes) {
    s << "<tr><td>" << to_string(m.mode) << "</td><td>" << m.lights_seen_in_segment << " / "
      << r.lights_in_segment << "</td><td>" << m.near_end_seen << " / " << m.near_end_lights
      << "</td><td>" << m.far_end_seen_m << "</td><td>" << g.far_ahead_m << "</td><td>&#177;"
      << r.far_tolerance_m << "</td><td>" << (m.pass ? "pass" : "FAIL") << "</td></tr>\n";
  }
  s << "</table></body></html>\n";
  return s.str();
}

std::vector<FeatureItem> part60_feature_items() {
  return {
      {"2.a",
       "runway definition, strobe lights, approach lights and runway edge white lights",
       5.0 * kMetresPerStatuteMile,
       {LightKind::edge, LightKind::approach, LightKind::approach_crossbar,
        LightKind::approach_side_row, LightKind::approach_flasher}},
      {"2.b",
       "visual approach aid lights (VASI or PAPI)",
       5.0 * kMetresPerStatuteMile,
       {LightKind::papi}},
      {"2.d", "runway centerline lights", 3.0 * kMetresPerStatuteMile, {LightKind::centreline}},
      {"2.e",
       "threshold lights and touchdown zone lights",
       2.0 * kMetresPerStatuteMile,
       {LightKind::threshold, LightKind::tdz}},
  };
}

std::vector<FeatureResult> run_features(const HybridEmulator& emulator, const Scene& scene,
                                        const Conditions& conditions,
                                        const std::vector<FeatureItem>& items) {
  if (scene.runway_ends.empty()) {
    throw std::invalid_argument("qtg features: the scene has no runway");
  }
  const RunwayEnd& end = scene.runway_ends.at(conditions.runway_end);
  std::vector<FeatureResult> out;
  for (const FeatureItem& item : items) {
    FeatureResult f;
    f.item = item;
    const auto of_item = [&](LightKind k) {
      return std::find(item.kinds.begin(), item.kinds.end(), k) != item.kinds.end();
    };
    for (const LightPoint& p : scene.lights) {
      if (of_item(p.kind)) ++f.lights_in_scene;
    }
    f.applicable = f.lights_in_scene > 0;
    f.eye = eye_on_approach(end, Metres(item.distance_m));
    f.pass = f.applicable;
    if (!f.applicable) {
      for (std::size_t k = 0; k < kQtgModeCount; ++k) f.modes[k].mode = kQtgModes[k];
      out.push_back(std::move(f));
      continue;
    }
    for (std::size_t k = 0; k < kQtgModeCount; ++k) {
      FeatureModeResult& mr = f.modes[k];
      mr.mode = kQtgModes[k];
      const ModeVerification v =
          verify_mode(emulator.emulate(conditions, f.eye, mr.mode), emulator.threshold());
      // Alone, or with the lights its fit could not tell it from: the group's share of the
      // item's lights against the highest threshold among them.
      std::map<std::pair<std::uint16_t, int>, std::pair<double, double>> groups;  // ΔE, E_t
      for (const LightMeasurement& m : v.lights) {
        if (!of_item(m.kind)) continue;
        if (m.seen) ++mr.lights_seen;
        mr.best_visibility = std::max(mr.best_visibility, m.resolved ? m.display_visibility : 0.0);
        auto& g = groups[{m.channel, m.group}];
        g.first += m.delivered_lx;
        g.second = std::max(g.second, m.display_threshold_lx);
      }
      for (const auto& [key, g] : groups) {
        if (!(g.second > 0.0)) continue;
        const double vd = g.first / g.second;
        mr.best_visibility = std::max(mr.best_visibility, vd);
        if (vd >= 1.0) ++mr.groups_seen;
      }
      mr.seen = mr.lights_seen > 0 || mr.groups_seen > 0;
      f.pass = f.pass && mr.seen;
    }
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace caligo::emulator
