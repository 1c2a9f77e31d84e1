#include "caligo/core/instrument.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace caligo {
namespace {

void require_positive(double v, const char* what) {
  if (!std::isfinite(v) || !(v > 0.0)) {
    throw std::invalid_argument(std::string(what) + " must be finite and > 0");
  }
}

bool koschmieder_cut_off(CandelaPerM2 background, const InstrumentOptions& options) {
  return options.koschmieder_cutoff_enabled && background < options.koschmieder_cutoff;
}

}  // namespace

std::string_view to_string(GoverningLaw law) {
  return law == GoverningLaw::allard ? "allard" : "koschmieder";
}

RvrReading instrument_rvr(PerMetre sigma, CandelaPerM2 background, Candela intensity,
                          const ThresholdModel& threshold, const InstrumentOptions& options) {
  require_positive(sigma.value(), "extinction sigma");
  require_positive(background.value(), "background luminance");
  require_positive(intensity.value(), "light intensity");
  RvrReading r;
  r.sigma = sigma;
  r.mor = mor_from_extinction(sigma);
  r.threshold = threshold.threshold(background);
  r.koschmieder = koschmieder_cut_off(background, options)
                      ? Metres(0.0)
                      : koschmieder_range(sigma, options.contrast_threshold);
  r.allard = allard_range(intensity, sigma, r.threshold);
  r.governing = r.allard >= r.koschmieder ? GoverningLaw::allard : GoverningLaw::koschmieder;
  r.rvr = r.governing == GoverningLaw::allard ? r.allard : r.koschmieder;
  return r;
}

ExtinctionSetting extinction_for_rvr(Metres rvr, CandelaPerM2 background, Candela intensity,
                                     const ThresholdModel& threshold,
                                     const InstrumentOptions& options) {
  require_positive(rvr.value(), "RVR");
  require_positive(background.value(), "background luminance");
  require_positive(intensity.value(), "light intensity");
  ExtinctionSetting s;
  s.threshold = threshold.threshold(background);
  s.sigma_koschmieder = koschmieder_extinction(rvr, options.contrast_threshold);
  s.sigma_allard = allard_extinction(intensity, rvr, s.threshold);
  if (koschmieder_cut_off(background, options)) {
    if (!(s.sigma_allard.value() > 0.0)) {
      throw std::domain_error(
          "with the Koschmieder cut-off in force only the lights set the RVR, and at this "
          "background and intensity they fall below threshold at " +
          format_number(allard_range(intensity, PerMetre(0.0), s.threshold).value(), 6) +
          " m even in clear air, short of the requested RVR");
    }
    s.sigma = s.sigma_allard;
    s.governing = GoverningLaw::allard;
  } else if (s.sigma_allard >= s.sigma_koschmieder) {
    s.sigma = s.sigma_allard;
    s.governing = GoverningLaw::allard;
  } else {
    s.sigma = s.sigma_koschmieder;
    s.governing = GoverningLaw::koschmieder;
  }
  s.mor = mor_from_extinction(s.sigma);
  return s;
}

void LightStepTable::validate() const {
  for (std::size_t i = 0; i < fraction_of_max.size(); ++i) {
    const double f = fraction_of_max[i];
    if (!std::isfinite(f) || !(f > 0.0) || f > 1.0) {
      throw std::invalid_argument("light step " + std::to_string(i + 1) +
                                  ": fraction of maximum must lie in (0, 1]");
    }
    if (i > 0 && !(f > fraction_of_max[i - 1])) {
      throw std::invalid_argument("light step " + std::to_string(i + 1) +
                                  " must be brighter than step " + std::to_string(i));
    }
  }
}

Candela intensity_at_step(Candela maximum, int step, const LightStepTable& table) {
  require_positive(maximum.value(), "maximum light intensity");
  if (step < 1 || step > 5) {
    throw std::invalid_argument("light step " + std::to_string(step) + " is outside 1..5");
  }
  table.validate();
  return maximum * table.fraction_of_max[static_cast<std::size_t>(step - 1)];
}

bool CircuitSteps::uniform() const {
  return std::all_of(own.begin(), own.end(), [&](std::int8_t s) { return s == 0 || s == all; });
}

CircuitSteps parse_circuit_steps(const std::string& text,
                                 const std::vector<std::string>& circuit_names) {
  const auto step_of = [&](const std::string& item, const std::string& v) {
    if (v.size() != 1 || v[0] < '1' || v[0] > '5') {
      throw std::invalid_argument("'" + item + "': a light step is 1..5");
    }
    return v[0] - '0';
  };
  CircuitSteps steps;
  std::vector<std::pair<int, int>> apart;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    start = comma + 1;
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos) {
      steps.all = step_of(item, item);
      continue;
    }
    const std::string name = item.substr(0, eq);
    int circuit = -1;
    for (std::size_t i = 0; i < circuit_names.size(); ++i) {
      if (circuit_names[i] == name) circuit = static_cast<int>(i);
    }
    if (circuit < 0 && !name.empty() &&
        std::all_of(name.begin(), name.end(), [](unsigned char c) { return std::isdigit(c); }) &&
        name.size() <= 2) {
      circuit = std::stoi(name);
    }
    if (circuit < 0 || circuit >= CircuitSteps::kCircuits) {
      std::string known;
      for (const std::string& n : circuit_names) known += (known.empty() ? "" : ", ") + n;
      throw std::invalid_argument("'" + item + "': no circuit '" + name +
                                  "' (the scene's: " + known + "; or a number 0..63)");
    }
    apart.emplace_back(circuit, step_of(item, item.substr(eq + 1)));
  }
  for (const auto& [circuit, step] : apart) {
    steps.own[static_cast<std::size_t>(circuit)] = static_cast<std::int8_t>(step);
  }
  return steps;
}

// --- Reporting ----------------------------------------------------------------------------------

std::string_view to_string(ReportingRules rules) {
  switch (rules) {
    case ReportingRules::faa:
      return "faa";
    case ReportingRules::faa_legacy:
      return "faa-legacy";
    case ReportingRules::icao:
      return "icao";
  }
  return "?";
}

ReportingRules parse_reporting_rules(std::string_view text) {
  if (text == "faa") return ReportingRules::faa;
  if (text == "faa-legacy") return ReportingRules::faa_legacy;
  if (text == "icao") return ReportingRules::icao;
  throw std::invalid_argument("unknown reporting rules '" + std::string(text) +
                              "': expected faa, faa-legacy or icao");
}

namespace {

struct Band {
  double from;  // first reportable value of the band
  double to;    // last reportable value of the band
  double step;  // increment inside the band
};

// Reportable scales, in the rules' own unit: the values from..to by step of each band. A value is
// rounded down onto the grid of the highest band whose `from` it reaches, and never beyond that
// band's `to` (so 900 ft, between the 100-ft and the 200-ft bands, reports as 800 ft).
struct Scale {
  double minimum;
  double maximum;
  std::array<Band, 3> bands;
  bool feet;
};

Scale scale_of(ReportingRules rules) {
  switch (rules) {
    case ReportingRules::faa:
      return {100, 6000, {{{100, 800, 100}, {1000, 3000, 200}, {3500, 6000, 500}}}, true};
    case ReportingRules::faa_legacy:
      return {600, 6000, {{{600, 3000, 200}, {3500, 6000, 500}, {6000, 6000, 500}}}, true};
    case ReportingRules::icao:
      return {50, 2000, {{{50, 400, 25}, {400, 800, 50}, {800, 2000, 100}}}, false};
  }
  throw std::invalid_argument("unknown reporting rules");
}

double round_down_onto_scale(double v, const Scale& s) {
  const Band* band = &s.bands[0];
  for (const Band& b : s.bands) {
    if (v >= b.from) band = &b;
  }
  return std::min(band->to, band->from + std::floor((v - band->from) / band->step) * band->step);
}

}  // namespace

ReportedRvr report_rvr(Metres rvr, ReportingRules rules) {
  if (std::isnan(rvr.value()) || rvr.value() < 0.0) {
    throw std::invalid_argument("report_rvr: RVR must be >= 0");
  }
  const Scale s = scale_of(rules);
  ReportedRvr r;
  r.in_feet = s.feet;
  const double in_unit = s.feet ? to_feet(rvr) : rvr.value();
  // Slack: an RVR that is a reportable value up to rounding error reports as that value.
  const double v = in_unit * (1.0 + 1e-9);
  double reported;
  if (v < s.minimum) {
    r.bound = ReportedRvr::Bound::below_minimum;
    reported = s.minimum;
  } else if (in_unit * (1.0 - 1e-9) > s.maximum) {
    r.bound = ReportedRvr::Bound::above_maximum;
    reported = s.maximum;
  } else {
    reported = round_down_onto_scale(v, s);
  }
  r.value = static_cast<int>(reported);
  r.value_m = s.feet ? feet(reported) : Metres(reported);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s%04d%s",
                r.bound == ReportedRvr::Bound::below_minimum   ? "M"
                : r.bound == ReportedRvr::Bound::above_maximum ? "P"
                                                               : "",
                r.value, s.feet ? "FT" : "");
  r.text = buf;
  return r;
}

bool is_runway_designator(std::string_view text) {
  if (text.size() < 2 || text.size() > 3) return false;
  if (!std::isdigit(static_cast<unsigned char>(text[0])) ||
      !std::isdigit(static_cast<unsigned char>(text[1])))
    return false;
  const int number = (text[0] - '0') * 10 + (text[1] - '0');
  if (number < 1 || number > 36) return false;
  return text.size() == 2 || text[2] == 'L' || text[2] == 'C' || text[2] == 'R';
}

std::string metar_rvr_group(std::string_view runway, const ReportedRvr& reported) {
  if (!is_runway_designator(runway)) {
    throw std::invalid_argument("runway designator '" + std::string(runway) +
                                "' is not 01..36 with an optional L, C or R");
  }
  return "R" + std::string(runway) + "/" + reported.text;
}

}  // namespace caligo
