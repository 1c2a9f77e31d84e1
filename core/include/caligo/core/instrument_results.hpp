// The RVR instrument's results in the one vocabulary the commands print (core/result.hpp):
// `caligo rvr forward`, `inverse` and `table` (docs/command-line.md lists the keys).
#pragma once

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

}  // namespace caligo
