#include "caligo/core/instrument_results.hpp"

#include "caligo/core/atmosphere.hpp"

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

}  // namespace caligo
