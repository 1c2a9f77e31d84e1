// The RVR instrument's results in the one vocabulary the commands print (core/result.hpp):
// `caligo rvr forward`, `inverse` and `table` (docs/command-line.md lists the keys).
#pragma once

#include <optional>
#include <span>
#include <string>

#include "caligo/core/approach_categories.hpp"
#include "caligo/core/instrument.hpp"
#include "caligo/core/result.hpp"
#include "caligo/core/threshold.hpp"

namespace caligo {

// An RVR as reported under `rules` (text, value, unit, value_m, bound) and, for a runway, its
// METAR group.
Result reported_rvr_result(Metres rvr, ReportingRules rules, const std::string& runway = {});

// What the instrument reads in an atmosphere: sigma, MOR, both laws' ranges, the RVR (m, ft), the
// governing law, the threshold (the caller adds its inputs).
Result rvr_reading_result(const RvrReading& r);

// The extinction a simulator renders for an RVR: sigma, MOR, the governing law, both laws'
// extinctions, the threshold.
Result extinction_setting_result(const ExtinctionSetting& s);

// `rvr table`'s rows: each approach category's minimum RVR under each lighting, with its
// extinction, MOR and governing law ("unreachable", nulls, where no atmosphere gives it).
Result rvr_table_rows(std::span<const StandardLighting> lightings, Candela light,
                      const ThresholdModel& threshold, const InstrumentOptions& options);

// `rvr threshold`: the model, B and E_t; with a light's angular diameter also its solid angle and
// the luminance a disc of that size must have to be just visible (E_t / Ω above B).
Result threshold_result(const ThresholdModel& model, CandelaPerM2 background,
                        std::optional<double> size_arcmin = std::nullopt);

// `rvr table`'s rows as the text table a reader scans: a heading with the model and the light,
// one line a row ('-' where unreachable); `sky` (a sky_result, or null) heads it when given.
std::string rvr_table_text(const Result& rows, std::string_view model, Candela light, int step,
                           const Result& sky);

}  // namespace caligo
