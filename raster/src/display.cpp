#include "caligo/raster/display.hpp"

#include <algorithm>
#include <cmath>

#include "caligo/core/toml_reader.hpp"

namespace caligo::raster {

Eotf Eotf::gamma(double g, CandelaPerM2 black, CandelaPerM2 peak) {
  if (!std::isfinite(g) || g < 1.0 || g > 4.0) {
    throw std::invalid_argument("EOTF gamma must lie in 1..4");
  }
  if (!std::isfinite(black.value()) || black.value() < 0.0 || !std::isfinite(peak.value()) ||
      !(peak > black) || peak.value() > 1e5) {
    throw std::invalid_argument("EOTF: need 0 <= black < peak <= 1e5 cd/m2");
  }
  Eotf e;
  e.gamma_ = g, e.black_ = black.value(), e.peak_ = peak.value();
  return e;
}

Eotf Eotf::table(std::vector<std::pair<double, double>> t) {
  if (t.size() < 2) throw std::invalid_argument("EOTF table: needs at least two points");
  if (t.front().first != 0.0 || t.back().first != 1.0) {
    throw std::invalid_argument("EOTF table: drive must run from 0 to 1");
  }
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i].first) || !std::isfinite(t[i].second) || t[i].second < 0.0 ||
        t[i].second > 1e5) {
      throw std::invalid_argument("EOTF table: point " + std::to_string(i + 1) +
                                  " must be finite, with luminance in 0..1e5 cd/m2");
    }
    if (i > 0 && !(t[i].first > t[i - 1].first && t[i].second > t[i - 1].second)) {
      throw std::invalid_argument("EOTF table: point " + std::to_string(i + 1) +
                                  " must rise in both drive and luminance");
    }
  }
  Eotf e;
  e.black_ = t.front().second, e.peak_ = t.back().second;
  e.table_ = std::move(t);
  return e;
}

CandelaPerM2 Eotf::luminance(double d) const {
  d = std::clamp(std::isfinite(d) ? d : 0.0, 0.0, 1.0);
  if (table_.empty()) return CandelaPerM2(black_ + (peak_ - black_) * std::pow(d, gamma_));
  const auto it = std::upper_bound(table_.begin(), table_.end(), d,
                                   [](double v, const auto& p) { return v < p.first; });
  if (it == table_.end()) return CandelaPerM2(peak_);
  const auto& hi = *it;
  const auto& lo = *(it - 1);
  return CandelaPerM2(lo.second + (hi.second - lo.second) * (d - lo.first) / (hi.first - lo.first));
}

double Eotf::drive(CandelaPerM2 l) const {
  const double v = l.value();
  if (!(v > black_)) return 0.0;  // also NaN
  if (v >= peak_) return 1.0;
  if (table_.empty()) return std::pow((v - black_) / (peak_ - black_), 1.0 / gamma_);
  const auto it = std::upper_bound(table_.begin(), table_.end(), v,
                                   [](double x, const auto& p) { return x < p.second; });
  const auto& hi = *it;
  const auto& lo = *(it - 1);
  return lo.first + (hi.first - lo.first) * (v - lo.second) / (hi.second - lo.second);
}

CandelaPerM2 Eotf::black() const {
  return CandelaPerM2(black_);
}
CandelaPerM2 Eotf::peak() const {
  return CandelaPerM2(peak_);
}

double DisplayProfile::vertical_fov_deg() const {
  const double h = horizontal_fov_deg * kDeg;
  return 2.0 * std::atan(std::tan(h / 2.0) * height_px / width_px) / kDeg;
}

std::vector<Channel> display_channels(const DisplayProfile& display, int count) {
  std::vector<Channel> channels = side_by_side_channels(count, display.horizontal_fov_deg);
  for (Channel& c : channels) {
    c.width_px = display.width_px, c.height_px = display.height_px;
    c.vertical_fov_deg = display.vertical_fov_deg();
  }
  return channels;
}

namespace {

using Reader = toml_support::Reader<DisplayError>;

// A channel's EOTF: its own gamma, or a measured table of (drive, fraction of the channel's own
// peak), from (0, 0) to (1, 1) — both on the shared EOTF's black and peak.
Eotf read_channel_eotf(const Reader& in, const toml::table& e, std::string_view name,
                       const Eotf& shared) {
  in.refuse_unknown_keys(e, {"gamma", "table"});
  if ((e.get("gamma") != nullptr) == (e.get("table") != nullptr)) {
    in.fail(e, name, "must give gamma or table, one of them");
  }
  const double black = shared.black().value(), peak = shared.peak().value();
  try {
    if (const toml::node* tab = e.get("table")) {
      const toml::array* rows = tab->as_array();
      if (rows == nullptr) in.fail(*tab, "table", "must be [[drive, fraction of peak], ...]");
      std::vector<std::pair<double, double>> points;
      std::vector<double> fractions;
      for (const toml::node& row : *rows) {
        const toml::array* pair = row.as_array();
        if (pair == nullptr || pair->size() != 2 || !pair->get(0)->value<double>() ||
            !pair->get(1)->value<double>()) {
          in.fail(*tab, "table", "must be [[drive, fraction of peak], ...] with two numbers a row");
        }
        fractions.push_back(*pair->get(1)->value<double>());
        // The ends exactly the shared black and peak.
        const double f = fractions.back();
        points.emplace_back(*pair->get(0)->value<double>(), f == 0.0 ? black
                                                            : f == 1.0
                                                                ? peak
                                                                : black + (peak - black) * f);
      }
      if (fractions.empty() || fractions.front() != 0.0 || fractions.back() != 1.0) {
        in.fail(*tab, "table", "must run from fraction 0 at drive 0 to fraction 1 at drive 1");
      }
      return Eotf::table(std::move(points));
    }
    return Eotf::gamma(in.number_in(e, "gamma", 1, 4, 2.2), CandelaPerM2(black),
                       CandelaPerM2(peak));
  } catch (const std::invalid_argument& ex) {
    throw DisplayError(in.where(e, name) + ": " + ex.what());
  }
}

}  // namespace

DisplayProfile parse_display(std::string_view text, const std::string& source) {
  const Reader in(source);
  const toml::table doc = in.parse(text);
  in.refuse_unknown_keys(doc, {"format", "version", "name", "raster", "calligraphic", "dac"});
  in.require_header(doc, "caligo.display");
  DisplayProfile p;
  p.name = in.optional_string(doc, "name").value_or(source);
  const toml::table* r = in.optional_table(doc, "raster");
  if (r == nullptr) throw DisplayError(source + ": needs a [raster] table");
  in.refuse_unknown_keys(*r, {"width_px", "height_px", "horizontal_fov_deg", "peak_cd_m2",
                              "black_cd_m2", "eotf", "primaries", "channel_eotf"});
  p.width_px = static_cast<int>(in.number_in(*r, "width_px", 16, 16384, 1920));
  p.height_px = static_cast<int>(in.number_in(*r, "height_px", 16, 16384, 1080));
  p.horizontal_fov_deg = in.number_in(*r, "horizontal_fov_deg", 1, 170, 60);
  const double peak = in.number_in(*r, "peak_cd_m2", 0.1, 1e5, 20.0);
  const double black = in.number_in(*r, "black_cd_m2", 0.0, 1e4, 0.02);
  try {
    const toml::table* e = in.optional_table(*r, "eotf");
    if (e == nullptr) {
      p.eotf = Eotf::gamma(2.2, CandelaPerM2(black), CandelaPerM2(peak));
    } else {
      in.refuse_unknown_keys(*e, {"gamma", "table"});
      if (e->get("gamma") && e->get("table")) {
        in.fail(*e, "eotf", "must give gamma or table, not both");
      }
      if (const toml::node* tab = e->get("table")) {
        const toml::array* rows = tab->as_array();
        if (rows == nullptr) in.fail(*tab, "table", "must be [[drive, cd/m2], ...]");
        std::vector<std::pair<double, double>> points;
        for (const toml::node& row : *rows) {
          const toml::array* pair = row.as_array();
          if (pair == nullptr || pair->size() != 2 || !pair->get(0)->value<double>() ||
              !pair->get(1)->value<double>()) {
            in.fail(*tab, "table", "must be [[drive, cd/m2], ...] with two numbers a row");
          }
          points.emplace_back(*pair->get(0)->value<double>(), *pair->get(1)->value<double>());
        }
        if (r->get("peak_cd_m2") || r->get("black_cd_m2")) {
          in.fail(*tab, "table", "sets black and peak itself: drop peak_cd_m2 and black_cd_m2");
        }
        p.eotf = Eotf::table(std::move(points));
      } else {
        p.eotf = Eotf::gamma(in.number_in(*e, "gamma", 1, 4, 2.2), CandelaPerM2(black),
                             CandelaPerM2(peak));
      }
    }
  } catch (const std::invalid_argument& ex) {
    throw DisplayError(in.where(*r, "eotf") + ": " + ex.what());
  }
  if (const std::optional<Primaries> pr = in.optional_primaries(*r, "primaries", p.primaries)) {
    p.primaries = *pr;
  }
  if (const toml::table* ch = in.optional_table(*r, "channel_eotf")) {
    in.refuse_unknown_keys(*ch, {"red", "green", "blue"});
    p.channel_eotfs = {p.eotf, p.eotf, p.eotf};
    const char* names[3] = {"red", "green", "blue"};
    for (std::size_t c = 0; c < 3; ++c) {
      if (const toml::table* e = in.optional_table(*ch, names[c])) {
        (*p.channel_eotfs)[c] = read_channel_eotf(in, *e, names[c], p.eotf);
      }
    }
  }
  return p;
}

DisplayProfile load_display(const std::string& path) {
  return parse_display(toml_support::read_text_file<DisplayError>(path, "display file"), path);
}

std::string_view default_display_toml() {
  return R"(# caligo's embedded default display: one raster channel of a hybrid projector.
format = "caligo.display"
version = 1
name = "caligo default: 20 cd/m2 raster projector, gamma 2.2"

[raster]
width_px = 1920
height_px = 1080
horizontal_fov_deg = 60
peak_cd_m2 = 20
black_cd_m2 = 0.02
eotf = { gamma = 2.2 }
primaries = { red = [0.640, 0.330], green = [0.300, 0.600], blue = [0.150, 0.060], white = [0.3127, 0.3290] }
)";
}

DisplayProfile default_display() {
  return parse_display(default_display_toml(), "<default display>");
}

}  // namespace caligo::raster
