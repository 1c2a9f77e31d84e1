#include "caligo/core/instrument_results.hpp"

#include <cstdio>

#include "caligo/core/atmosphere.hpp"
#include "caligo/core/threshold.hpp"

namespace caligo {

Result reported_rvr_result(Metres rvr, ReportingRules rules, const std::string& runway) {
  const ReportedRvr rep = report_rvr(rvr, rules);
  Result r;
  r["rules"] = std::string(to_string(rules));
  r["text"] = rep.text;
  r["value"] = rep.value;
  r["unit"] = rep.in_feet ? "ft" : "m";
  r["value_m"] = rep.value_m.value();
  r["bound"] = rep.bound == ReportedRvr::Bound::below_minimum   ? "below_minimum"
               : rep.bound == ReportedRvr::Bound::above_maximum ? "above_maximum"
                                                                : "none";
  if (!runway.empty()) r["metar"] = metar_rvr_group(runway, rep);
  return r;
}

Result rvr_reading_result(const RvrReading& r) {
  Result out;
  out["sigma_per_m"] = r.sigma.value();
  out["mor_m"] = r.mor.value();
  out["koschmieder_m"] = r.koschmieder.value();
  out["allard_m"] = r.allard.value();
  out["rvr_m"] = r.rvr.value();
  out["rvr_ft"] = to_feet(r.rvr);
  out["governing"] = std::string(to_string(r.governing));
  return out;
}

Result extinction_setting_result(const ExtinctionSetting& s) {
  Result out;
  out["sigma_per_m"] = s.sigma.value();
  out["mor_m"] = s.mor.value();
  out["governing"] = std::string(to_string(s.governing));
  out["sigma_koschmieder_per_m"] = s.sigma_koschmieder.value();
  out["sigma_allard_per_m"] = s.sigma_allard.value();
  return out;
}

Result rvr_table_rows(std::span<const StandardLighting> lightings, Candela light,
                      const ThresholdModel& threshold, const InstrumentOptions& options) {
  Result rows = Result::array();
  for (const ApproachCategory& c : kApproachCategories) {
    for (const StandardLighting& l : lightings) {
      const Metres rvr_m = feet(c.minimum_rvr_ft);
      const CandelaPerM2 b = l.background;
      Result row;
      row["category"] = c.name;
      row["rvr_ft"] = c.minimum_rvr_ft;
      row["rvr_m"] = rvr_m.value();
      row["lighting"] = l.name;
      row["background_cd_m2"] = b.value();
      try {
        const ExtinctionSetting s = extinction_for_rvr(rvr_m, b, light, threshold, options);
        row["sigma_per_m"] = s.sigma.value();
        row["mor_m"] = s.mor.value();
        row["governing"] = std::string(to_string(s.governing));
        row["threshold_lx"] = s.threshold.value();
      } catch (const std::domain_error&) {
        row["sigma_per_m"] = nullptr;
        row["mor_m"] = nullptr;
        row["governing"] = "unreachable";
        row["threshold_lx"] = threshold.threshold(b).value();
      }
      rows.push_back(row);
    }
  }
  return rows;
}

Result threshold_result(const ThresholdModel& model, CandelaPerM2 background,
                        std::optional<double> size_arcmin) {
  std::optional<Radians> size;
  if (size_arcmin) size = arc_minutes(*size_arcmin);
  Result out;
  out["model"] = std::string(model.name());
  out["background_cd_m2"] = background.value();
  out["threshold_lx"] = model.threshold(background, size).value();
  if (size) {
    out["size_arcmin"] = *size_arcmin;
    out["solid_angle_sr"] = disc_solid_angle(*size).value();
    out["threshold_luminance_cd_m2"] = threshold_luminance(model, background, *size).value();
  }
  return out;
}

std::string rvr_table_text(const Result& rows, std::string_view model, Candela light, int step,
                           const Result& sky) {
  std::string text;
  char line[256];
  if (!sky.is_null()) {
    std::snprintf(line, sizeof line,
                  "sky at %s: sun elevation %.2f deg, ambient %s lx, background %s cd/m2\n",
                  sky["time"].get<std::string>().c_str(), sky["sun"]["elevation_deg"].get<double>(),
                  format_number(sky["ambient_illuminance_lx"].get<double>(), 4).c_str(),
                  format_number(sky["background_luminance_cd_m2"].get<double>(), 4).c_str());
    text += line;
  }
  std::snprintf(line, sizeof line, "RVR inverse: threshold %s, lights %s cd (step %d)\n",
                std::string(model).c_str(), format_number(light.value(), 6).c_str(), step);
  text += line;
  std::snprintf(line, sizeof line, "%-13s %8s %8s  %-9s %12s %13s %10s  %-11s\n", "category",
                "RVR ft", "RVR m", "lighting", "B cd/m2", "sigma /m", "MOR m", "governing");
  text += line;
  for (const Result& r : rows) {
    const bool ok = !r["sigma_per_m"].is_null();
    std::snprintf(line, sizeof line, "%-13s %8.0f %8.1f  %-9s %12.4g %13s %10s  %-11s\n",
                  r["category"].get<std::string>().c_str(), r["rvr_ft"].get<double>(),
                  r["rvr_m"].get<double>(), r["lighting"].get<std::string>().c_str(),
                  r["background_cd_m2"].get<double>(),
                  ok ? format_number(r["sigma_per_m"].get<double>(), 6).c_str() : "-",
                  ok ? format_number(r["mor_m"].get<double>(), 6).c_str() : "-",
                  r["governing"].get<std::string>().c_str());
    text += line;
  }
  return text;
}

}  // namespace caligo
