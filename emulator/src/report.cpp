#include "caligo/emulator/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string_view>

namespace caligo::emulator {
namespace {

std::string num(double v, int digits = 4) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// Series colours (mode order: raster, calligraphic, mixed, split; then further curves).
constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c",
                                    "#9467bd", "#ff7f0e", "#8c564b"};

// One SVG plot with linear or log10 axes.
class Plot {
 public:
  static constexpr int kWidth = 900;
  static constexpr int kLeft = 80, kRight = 250, kTop = 40, kBottom = 56;

  Plot(std::string title, std::string signature, double x0, double x1, bool log_x, double y0,
       double y1, bool log_y, std::string x_label, std::string y_label, int height = 380)
      : height_(height),
        title_(std::move(title)),
        signature_(std::move(signature)),
        x0_(x0),
        x1_(x1),
        y0_(y0),
        y1_(y1),
        log_x_(log_x),
        log_y_(log_y),
        x_label_(std::move(x_label)),
        y_label_(std::move(y_label)) {}

  void line(const std::vector<std::pair<double, double>>& pts, const char* colour,
            const std::string& label, bool dashed = false) {
    std::string d;
    for (const auto& [x, y] : pts) {
      if (!usable(x, y)) continue;
      d += (d.empty() ? "M" : " L") + num(px(x), 6) + "," + num(py(y), 6);
    }
    if (d.empty()) return;
    body_ << "<path d=\"" << d << "\" fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2\""
          << (dashed ? " stroke-dasharray=\"6 4\"" : "") << "/>\n";
    legend(colour, label, false);
  }
  void points(const std::vector<std::pair<double, double>>& pts, const char* colour,
              const std::string& label, double radius = 3.0) {
    int n = 0;
    for (const auto& [x, y] : pts) {
      if (!usable(x, y)) continue;
      body_ << "<circle cx=\"" << num(px(clamp_x(x)), 6) << "\" cy=\"" << num(py(clamp_y(y)), 6)
            << "\" r=\"" << radius << "\" fill=\"" << colour << "\" fill-opacity=\"0.75\"/>\n";
      ++n;
    }
    legend(colour, label + " (" + std::to_string(n) + ")", true);
  }
  // A filled polygon (linear axes), and its legend entry when labelled.
  void polygon(const std::vector<std::pair<double, double>>& pts, const std::string& fill,
               double opacity, const std::string& stroke, const std::string& label) {
    std::string d;
    for (const auto& [x, y] : pts) d += num(px(x), 6) + "," + num(py(y), 6) + " ";
    body_ << "<polygon points=\"" << d << "\" fill=\"" << fill << "\" fill-opacity=\"" << opacity
          << "\" stroke=\"" << stroke << "\" stroke-width=\"1\"/>\n";
    if (!label.empty()) legend(fill.c_str(), label, true);
  }
  // A marker with a black ring (hollow: the ring alone).
  void marker(double x, double y, const std::string& fill, bool hollow, double radius) {
    body_ << "<circle cx=\"" << num(px(x), 6) << "\" cy=\"" << num(py(y), 6) << "\" r=\"" << radius
          << "\" fill=\"" << (hollow ? "none" : fill) << "\" stroke=\"#000\""
          << " stroke-width=\"1\"/>\n";
  }
  void legend_entry(const std::string& colour, const std::string& label) {
    legend(colour.c_str(), label, true);
  }
  // Everything drawn from here on clipped to `pts` (a polygon of data coordinates).
  void clip_to(const std::vector<std::pair<double, double>>& pts, const std::string& id) {
    std::string d;
    for (const auto& [x, y] : pts) d += num(px(x), 6) + "," + num(py(y), 6) + " ";
    body_ << "<clipPath id=\"" << id << "\"><polygon points=\"" << d << "\"/></clipPath>\n"
          << "<g clip-path=\"url(#" << id << ")\">\n";
    ++open_groups_;
  }
  void end_clip() {
    if (open_groups_ > 0) body_ << "</g>\n", --open_groups_;
  }

  void vline(double x, const char* colour, const std::string& label) {
    if (!usable(x, log_y_ ? y0_ : 0.0) && !(x > 0.0 || !log_x_)) return;
    body_ << "<line x1=\"" << num(px(x), 6) << "\" x2=\"" << num(px(x), 6) << "\" y1=\"" << kTop
          << "\" y2=\"" << height_ - kBottom << "\" stroke=\"" << colour
          << "\" stroke-width=\"1.5\" stroke-dasharray=\"4 3\"/>\n";
    legend(colour, label, false);
  }
  void hline(double y, const char* colour, const std::string& label) {
    body_ << "<line x1=\"" << kLeft << "\" x2=\"" << kWidth - kRight << "\" y1=\"" << num(py(y), 6)
          << "\" y2=\"" << num(py(y), 6) << "\" stroke=\"" << colour
          << "\" stroke-width=\"1.5\" stroke-dasharray=\"4 3\"/>\n";
    legend(colour, label, false);
  }

  [[nodiscard]] std::string svg() const {
    std::ostringstream s;
    s << "<svg class=\"plot\" data-signature=\"" << signature_
      << "\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\"" << height_
      << "\" viewBox=\"0 0 " << kWidth << " " << height_ << "\" role=\"img\" aria-label=\""
      << html_escape(title_) << "\">\n";
    s << "<rect x=\"0\" y=\"0\" width=\"" << kWidth << "\" height=\"" << height_
      << "\" fill=\"#ffffff\"/>\n";
    s << "<rect x=\"0\" y=\"0\" width=\"" << kWidth << "\" height=\"8\" fill=\"" << signature_
      << "\"/>\n";
    s << "<text x=\"" << kLeft << "\" y=\"28\" font-size=\"15\" font-family=\"sans-serif\">"
      << html_escape(title_) << "</text>\n";
    // Axes, grid and ticks.
    const int right = kWidth - kRight, bottom = height_ - kBottom;
    s << "<rect x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\"" << right - kLeft
      << "\" height=\"" << bottom - kTop << "\" fill=\"none\" stroke=\"#444\"/>\n";
    for (const double t : ticks(x0_, x1_, log_x_)) {
      s << "<line x1=\"" << num(px(t), 6) << "\" x2=\"" << num(px(t), 6) << "\" y1=\"" << kTop
        << "\" y2=\"" << bottom << "\" stroke=\"#ddd\"/>";
      s << "<text x=\"" << num(px(t), 6) << "\" y=\"" << bottom + 16
        << "\" font-size=\"11\" text-anchor=\"middle\" font-family=\"sans-serif\">"
        << tick_label(t, log_x_) << "</text>\n";
    }
    for (const double t : ticks(y0_, y1_, log_y_)) {
      s << "<line x1=\"" << kLeft << "\" x2=\"" << right << "\" y1=\"" << num(py(t), 6)
        << "\" y2=\"" << num(py(t), 6) << "\" stroke=\"#ddd\"/>";
      s << "<text x=\"" << kLeft - 6 << "\" y=\"" << num(py(t) + 4, 6)
        << "\" font-size=\"11\" text-anchor=\"end\" font-family=\"sans-serif\">"
        << tick_label(t, log_y_) << "</text>\n";
    }
    s << "<text x=\"" << (kLeft + right) / 2 << "\" y=\"" << height_ - 14
      << "\" font-size=\"12\" text-anchor=\"middle\" font-family=\"sans-serif\">"
      << html_escape(x_label_) << "</text>\n";
    s << "<text x=\"16\" y=\"" << (kTop + bottom) / 2
      << "\" font-size=\"12\" text-anchor=\"middle\" "
      << "font-family=\"sans-serif\" transform=\"rotate(-90 16 " << (kTop + bottom) / 2 << ")\">"
      << html_escape(y_label_) << "</text>\n";
    // The data clipped to the axes' box.
    const std::string clip = "clip-" + signature_.substr(1);
    s << "<clipPath id=\"" << clip << "\"><rect x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\""
      << right - kLeft << "\" height=\"" << bottom - kTop << "\"/></clipPath>\n";
    s << "<g clip-path=\"url(#" << clip << ")\">\n"
      << body_.str() << "</g>\n"
      << legend_.str() << "</svg>\n";
    return s.str();
  }

 private:
  [[nodiscard]] bool usable(double x, double y) const {
    return std::isfinite(x) && std::isfinite(y) && (!log_x_ || x > 0.0) && (!log_y_ || y > 0.0);
  }
  [[nodiscard]] double clamp_x(double x) const { return std::clamp(x, x0_, x1_); }
  [[nodiscard]] double clamp_y(double y) const { return std::clamp(y, y0_, y1_); }
  [[nodiscard]] double px(double x) const {
    const double f = log_x_
                         ? (std::log10(x) - std::log10(x0_)) / (std::log10(x1_) - std::log10(x0_))
                         : (x - x0_) / (x1_ - x0_);
    return kLeft + f * (kWidth - kRight - kLeft);
  }
  [[nodiscard]] double py(double y) const {
    const double f = log_y_
                         ? (std::log10(y) - std::log10(y0_)) / (std::log10(y1_) - std::log10(y0_))
                         : (y - y0_) / (y1_ - y0_);
    return (height_ - kBottom) - f * (height_ - kBottom - kTop);
  }
  static std::vector<double> ticks(double a, double b, bool log) {
    std::vector<double> t;
    if (log) {
      for (int e = static_cast<int>(std::ceil(std::log10(a) - 1e-9));
           e <= static_cast<int>(std::floor(std::log10(b) + 1e-9)); ++e) {
        t.push_back(std::pow(10.0, e));
      }
      return t;
    }
    const double span = b - a;
    const double raw = span / 6.0;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    const double step = raw / mag < 2 ? 2 * mag : raw / mag < 5 ? 5 * mag : 10 * mag;
    for (double v = std::ceil(a / step) * step; v <= b + 1e-9 * span; v += step) t.push_back(v);
    return t;
  }
  static std::string tick_label(double v, bool log) {
    if (log) {
      const int e = static_cast<int>(std::lround(std::log10(v)));
      return e == 0   ? "1"
             : e == 1 ? "10"
                      : "10<tspan dy=\"-5\" font-size=\"9\">" + std::to_string(e) + "</tspan>";
    }
    return num(v, 6);
  }
  void legend(const char* colour, const std::string& label, bool dot) {
    if (label.empty()) return;
    const int x = kWidth - kRight + 14, y = kTop + 10 + 20 * legend_items_++;
    if (dot) {
      legend_ << "<circle cx=\"" << x + 8 << "\" cy=\"" << y - 4 << "\" r=\"4\" fill=\"" << colour
              << "\"/>";
    } else {
      legend_ << "<line x1=\"" << x << "\" x2=\"" << x + 16 << "\" y1=\"" << y - 4 << "\" y2=\""
              << y - 4 << "\" stroke=\"" << colour << "\" stroke-width=\"2\"/>";
    }
    legend_ << "<text x=\"" << x + 22 << "\" y=\"" << y
            << "\" font-size=\"11\" font-family=\"sans-serif\">" << html_escape(label)
            << "</text>\n";
  }

  int height_;
  int open_groups_ = 0;
  std::string title_, signature_;
  double x0_, x1_, y0_, y1_;
  bool log_x_, log_y_;
  std::string x_label_, y_label_;
  std::ostringstream body_, legend_;
  int legend_items_ = 0;
};

// A distinct, saturated colour per plot for the band across its top.
std::string signature_colour(int k) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", 40 + (k * 37) % 200, 200 - (k * 53) % 160,
                60 + (k * 91) % 190);
  return buf;
}

std::string kind_name(LightKind k) {
  return std::string(to_string(k));
}

}  // namespace

std::string html_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// The colour each Annex 14 region is drawn in, and a label.
const char* region_fill(SignalColour c) {
  switch (c) {
    case SignalColour::red:
      return "#e53935";
    case SignalColour::yellow:
      return "#fdd835";
    case SignalColour::green:
      return "#43a047";
    case SignalColour::blue:
      return "#1e88e5";
    case SignalColour::white:
      return "#bdbdbd";
    case SignalColour::variable_white:
      return "#8d6e63";
  }
  return "#bdbdbd";
}

// The CIE 1931 xy diagram: the spectrum locus, the Annex 14 regions inside it, each gamut's
// triangle, and every light colour of the cases: as the scene specifies it (a ring), as its path
// meant to show it (a dot) and as the verifier measured it (a small dot, lights checked for
// colour).
std::string chromaticity_diagram(const ReportInput& in, const std::string& signature) {
  Plot p("CIE 1931 chromaticity: ICAO Annex 14 colours, display gamuts, light colours", signature,
         0.0, 0.8, false, 0.0, 0.9, false, "x", "y", 740);
  std::vector<std::pair<double, double>> locus;
  for (const Chromaticity& c : spectrum_locus()) locus.emplace_back(c.x, c.y);
  p.polygon(locus, "#fafafa", 1.0, "#222", "");
  p.clip_to(locus, "locus-" + signature.substr(1));
  for (int k = 0; k < kSignalColourCount; ++k) {
    const auto colour = static_cast<SignalColour>(k);
    const auto pieces = annex14_polygons(colour);
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      std::vector<std::pair<double, double>> pts;
      for (const Chromaticity& c : pieces[i]) pts.emplace_back(c.x, c.y);
      p.polygon(pts, region_fill(colour), 0.35, region_fill(colour),
                i == 0 ? "Annex 14 " + std::string(to_string(colour)) : std::string());
    }
  }
  p.end_clip();
  int g = 0;
  for (const auto& [label, primaries] : in.gamuts) {
    const std::vector<std::pair<double, double>> tri = {{primaries.red.x, primaries.red.y},
                                                        {primaries.green.x, primaries.green.y},
                                                        {primaries.blue.x, primaries.blue.y},
                                                        {primaries.red.x, primaries.red.y}};
    p.line(tri, kColours[g % 6], "gamut: " + label, g > 0);
    ++g;
  }
  // Each distinct (specified, shown) pair once; the measured colours of the lights checked.
  std::vector<std::pair<Chromaticity, Chromaticity>> seen;
  for (const ReportCase& c : in.cases) {
    for (const ModeVerification& m : c.verification.modes) {
      for (const LightMeasurement& l : m.lights) {
        const auto pair = std::pair{l.specified_colour, l.shown_colour};
        if (std::find(seen.begin(), seen.end(), pair) == seen.end()) seen.push_back(pair);
        if (l.colour_drawn && l.colour_measured && l.display_visibility >= 10.0) {
          p.marker(l.measured_colour.x, l.measured_colour.y, "#000", false, 1.5);
        }
      }
    }
  }
  for (const auto& [specified, shown] : seen) {
    const char* fill = "#9e9e9e";
    if (const auto colour = classify_annex14(specified)) fill = region_fill(*colour);
    p.marker(specified.x, specified.y, fill, true, 6.0);
    p.marker(shown.x, shown.y, fill, false, 3.5);
  }
  p.legend_entry("#000", "ring: specified");
  p.legend_entry("#000", "dot: shown, small: measured");
  return p.svg();
}

namespace {

// The page's head: its style, title, what it shows of and how its figures are measured.
void report_head(std::ostringstream& h, const ReportInput& in) {
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>"
    << html_escape(in.title) << "</title>\n<style>\n"
    << "body{font-family:sans-serif;margin:24px;color:#222;max-width:1000px}"
    << "table{border-collapse:collapse;margin:8px 0 16px}"
    << "td,th{border:1px solid #bbb;padding:3px 8px;text-align:right;font-size:13px}"
    << "th{background:#eee}td.l,th.l{text-align:left}.pass{color:#1a7f37;font-weight:bold}"
    << ".fail{color:#c62828;font-weight:bold}svg.plot{display:block;margin:8px 0 20px}\n"
    << "</style></head><body>\n<h1>" << html_escape(in.title) << "</h1>\n";
  h << "<p>Scene: " << html_escape(in.scene) << "<br>Display: " << html_escape(in.display)
    << "<br>Threshold model the display is calibrated to: " << html_escape(in.threshold_model)
    << "</p>\n";
  h << "<p>Every figure below is measured from the emulated display's luminance: the composite "
       "of the raster video (through the display's EOTF) and the calligraphic beam, against the "
       "same display with the lights off. Modes: <b>raster</b> draws every light on the raster "
       "path, <b>calligraphic</b> every light on the beam, <b>mixed</b> the hybrid display as it "
       "runs (the scheduler's own path for every light), <b>split</b> the same with every light "
       "of odd id held to raster, so that both paths draw side by side.</p>\n";
}

// One row a case: the RVR set and seen in each mode, the lights compared, the verdict.
void summary_table(std::ostringstream& h, const ReportInput& in) {
  h << "<h2>Summary</h2>\n<table><tr><th class=\"l\">case</th><th>RVR set (m)</th>"
       "<th>RVR seen raster (m)</th><th>calligraphic (m)</th><th>mixed (m)</th><th>split (m)</th>"
       "<th>lights compared</th><th>max energy difference</th><th>result</th></tr>\n";
  for (const ReportCase& c : in.cases) {
    const Verification& v = c.verification;
    h << "<tr><td class=\"l\">" << html_escape(c.label) << "</td><td>" << num(v.rvr_set_m, 4)
      << "</td>";
    for (const ModeVerification& m : v.modes) h << "<td>" << num(m.rvr_seen_m, 4) << "</td>";
    h << "<td>" << v.compared << "</td><td>" << num(100.0 * v.max_energy_error, 3) << " %</td>"
      << "<td class=\"" << (v.pass ? "pass\">pass" : "fail\">FAIL") << "</td></tr>\n";
  }
  h << "</table>\n";
}

// Every threshold function the report compares, over B = 1e-4..1e4 cd/m².
void threshold_plot(std::ostringstream& h, const ReportInput& in, int& plot_index) {
  Plot p("Visual threshold E_t against background luminance B", signature_colour(plot_index++),
         1e-4, 1e4, true, 1e-7, 1e-2, true, "background luminance B (cd/m²)",
         "threshold illuminance E_t (lx)");
  int k = 0;
  for (const auto& [label, model] : in.thresholds) {
    std::vector<std::pair<double, double>> pts;
    for (int i = 0; i <= 160; ++i) {
      const double b = std::pow(10.0, -4.0 + 8.0 * i / 160.0);
      pts.emplace_back(b, model->threshold(CandelaPerM2(b)).value());
    }
    p.line(pts, kColours[(3 + k++) % 6], label);
  }
  h << "<h2>Threshold functions</h2>\n" << p.svg();
}

// A case: its conditions, each mode's counts and farthest lights, and its two plots (V_d against
// distance; the calligraphic against the raster illuminance).
void case_section(std::ostringstream& h, const ReportCase& c, int& plot_index) {
  const Verification& v = c.verification;
  h << "<h2>" << html_escape(c.label) << "</h2>\n<p>RVR set " << num(v.rvr_set_m, 4)
    << " m; horizon luminance " << num(c.background_cd_m2, 3) << " cd/m²; extinction "
    << num(c.sigma_per_m, 4) << " /m; "
    << (v.lights_govern ? "Allard's law (the lights) governs" : "Koschmieder's law governs")
    << ".</p>\n<table><tr><th class=\"l\">mode</th><th>lights drawn</th><th>raster</th>"
       "<th>calligraphic</th><th>seen</th><th>unresolved</th><th>cut by the firmware</th>"
       "<th>beam used / budget (ms)</th>";
  for (const LightKind k : {LightKind::edge, LightKind::centreline, LightKind::tdz}) {
    h << "<th>farthest " << kind_name(k) << " (m)</th>";
  }
  h << "<th>RVR check</th></tr>\n";
  for (std::size_t i = 0; i < v.modes.size(); ++i) {
    const ModeVerification& m = v.modes[i];
    h << "<tr><td class=\"l\">" << to_string(m.mode) << "</td><td>" << m.lights_drawn << "</td><td>"
      << m.raster_lights << "</td><td>" << m.calligraphic_lights << "</td><td>" << m.lights_seen
      << "</td><td>" << m.lights_unresolved << "</td><td>" << m.lights_cut << "</td><td>"
      << num(m.beam_used_s * 1e3, 3) << " / " << num(m.beam_budget_s * 1e3, 3) << "</td>";
    for (const LightKind k : {LightKind::edge, LightKind::centreline, LightKind::tdz}) {
      h << "<td>" << num(m.farthest_seen_m[static_cast<std::size_t>(k)], 4) << "</td>";
    }
    h << "<td class=\"" << (v.rvr_pass[i] ? "pass\">pass" : "fail\">FAIL") << "</td></tr>\n";
  }
  h << "</table>\n";

  double far = v.rvr_set_m * 1.3;
  for (const ModeVerification& m : v.modes) {
    for (const LightMeasurement& l : m.lights) far = std::max(far, l.range_m);
  }
  Plot vis("Delivered visibility V_d against distance — " + c.label, signature_colour(plot_index++),
           0.0, std::ceil(far / 100.0) * 100.0, false, 0.1, 1e4, true, "distance from the eye (m)",
           "delivered visibility V_d = ΔE / E_t(B_d)");
  for (std::size_t i = 0; i < v.modes.size(); ++i) {
    std::vector<std::pair<double, double>> pts;
    for (const LightMeasurement& l : v.modes[i].lights) {
      if (l.resolved) pts.emplace_back(l.range_m, std::max(l.display_visibility, 0.1));
    }
    vis.points(pts, kColours[i], std::string(to_string(v.modes[i].mode)),
               3.5 - 0.7 * static_cast<double>(i));
  }
  vis.hline(1.0, "#555", "threshold V_d = 1");
  vis.vline(v.rvr_set_m, "#000", "RVR set");
  h << vis.svg();

  double worst = 0.05;
  for (const LightComparison& cmp : v.comparisons) {
    if (cmp.compared) worst = std::max(worst, 1.2 * 100.0 * cmp.relative_error);
  }
  Plot err("Delivered illuminance, calligraphic against raster — " + c.label,
           signature_colour(plot_index++), 0.0, std::ceil(far / 100.0) * 100.0, false,
           -std::max(worst, 2.5), std::max(worst, 2.5), false, "distance from the eye (m)",
           "(E_calligraphic − E_raster) / E_raster (%)");
  std::vector<std::pair<double, double>> pts;
  for (const LightComparison& cmp : v.comparisons) {
    if (!cmp.compared) continue;
    pts.emplace_back(cmp.range_m, 100.0 * (cmp.calligraphic_lx - cmp.raster_lx) / cmp.raster_lx);
  }
  err.points(pts, kColours[4], "lights within both ceilings");
  err.hline(2.0, "#888888", "±2 % tolerance");
  err.hline(-2.0, "#888888", "");
  h << err.svg();
}

}  // namespace

std::string html_report(const ReportInput& in) {
  std::ostringstream h;
  int plot_index = 0;
  report_head(h, in);
  summary_table(h, in);
  threshold_plot(h, in, plot_index);
  h << "<h2>Colour</h2>\n<p>Each light's colour as the scene specifies it (ring, inside its ICAO "
       "Annex 14 region), as its path meant to show it (dot: a colour outside the display's "
       "gamut desaturated toward its white at constant luminance) and as the verifier measured "
       "it on the emulated display (small dots: lights drawn in colour, seen at V_d ≥ 10).</p>\n"
    << chromaticity_diagram(in, signature_colour(plot_index++));

  for (const ReportCase& c : in.cases) case_section(h, c, plot_index);
  h << "</body></html>\n";
  return h.str();
}

ReportCurves report_curves(const ThresholdModel& chosen) {
  ReportCurves c;
  c.emplace_back("FAA", std::make_unique<FaaThreshold>());
  c.emplace_back("ICAO", std::make_unique<IcaoThreshold>());
  c.emplace_back("Blackwell (F = 1)", std::make_unique<BlackwellThreshold>());
  if (const auto* custom = dynamic_cast<const CustomThreshold*>(&chosen)) {
    c.emplace_back("custom: " + custom->label(), std::make_unique<CustomThreshold>(*custom));
  }
  return c;
}

ReportInput report_input(const std::string& scene, const ThresholdModel& chosen,
                         const HybridEmulator& emulator, const ReportCurves& curves) {
  ReportInput r;
  r.scene = scene;
  r.display = emulator.display().name + " + " + emulator.projector().name;
  r.gamuts.emplace_back("raster display", emulator.display().primaries);
  if (emulator.projector().primaries) {
    r.gamuts.emplace_back("beam", *emulator.projector().primaries);
  }
  r.threshold_model = std::string(chosen.name());
  for (const auto& [label, model] : curves) r.thresholds.emplace_back(label, model.get());
  return r;
}

std::string check_report_html(const std::string& scene, const ThresholdModel& chosen,
                              const HybridEmulator& emulator, const Verification& v,
                              const Conditions& conditions) {
  const ReportCurves curves = report_curves(chosen);
  ReportInput r = report_input(scene, chosen, emulator, curves);
  r.title = "caligo check";
  r.cases.push_back(
      {"RVR " + std::to_string(static_cast<int>(std::lround(conditions.rvr.value()))) + " m", v,
       conditions.background.value(), conditions.extinction.sigma.value()});
  return html_report(r);
}

}  // namespace caligo::emulator
