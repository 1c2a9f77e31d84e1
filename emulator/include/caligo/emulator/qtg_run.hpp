// The Part 60 visual tests run from a user's settings (setup/pipeline_setup.hpp): one VGS or
// feature-recognition case, a test matrix's shard as JSON lines, and the shards merged again
// with their report (docs/qtg.md). What `caligo qtg vgs|features|merge` does, as library calls a
// test suite, a job runner or the Python module can make.
#pragma once

#include <span>

#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "caligo/core/result.hpp"
#include "caligo/emulator/qtg.hpp"
#include "caligo/emulator/qtg_matrix.hpp"
#include "caligo/host/display_setup.hpp"
#include "caligo/setup/pipeline_setup.hpp"

namespace caligo::emulator {

struct QtgCaseResult {
  Result result;  // the case's keys (vgs_result or features_result, with its conditions)
  bool pass = false;
  std::string report_html;  // the VGS side view, when a report path was given
};

// One VGS case: the aircraft (a file, docs/aircraft-format.md; empty: the default narrow-body)
// with its main wheels `height` above the runway on the approach the settings give. `lights`
// keeps the per-light list; a non-empty `report_path` is named in the result and its page made
// (the caller writes it). SettingError naming --aircraft, --height or a pipeline option.
QtgCaseResult run_vgs_case(const setup::ConditionSettings& settings,
                           const std::string& aircraft_file, const std::string& height,
                           const host::DisplaySetup& display, bool lights = true,
                           const std::string& report_path = {});

// One feature-recognition case: the conditions the settings give at `visibility` — the MOR the
// RVR instrument reads, or the flight visibility with --visibility-mode flight. `items_out`
// receives the items for a text table.
QtgCaseResult run_features_case(const setup::ConditionSettings& settings,
                                const std::string& visibility, const host::DisplaySetup& display,
                                std::vector<FeatureResult>* items_out = nullptr);

// `qtg features` without --json: one row an item (its distance, seen or not in each mode, its
// verdict and description), then the visibility, what it is, the RVR read and the verdict.
std::string features_table_text(std::span<const FeatureResult> items, const QtgCaseResult& r);

// A matrix's shard: each of its cases run on `base` with the matrix's axes in place of the
// settings they replace, one JSON line a case to `lines` (case, cases, matrix, test, parameters,
// result, pass), `progress` told after each. Returns whether every case passed. A case whose
// settings cannot be taken is a SettingError naming --matrix, the case and its parameters.
struct QtgShardProgress {
  std::size_t case_index = 0, cases = 0;  // the case just run, of the matrix's
  std::size_t done = 0, in_shard = 0;     // how many of the shard's are done
  bool pass = false;
};
bool run_qtg_shard(const QtgMatrix& matrix, Shard shard, const setup::ConditionSettings& base,
                   const std::string& aircraft_file, std::ostream& lines,
                   const std::function<void(const QtgShardProgress&)>& progress = {});

// A shard's lines that cannot be merged: a file unreadable, a line not a qtg line or from another
// matrix, a case twice or past the end, or cases missing (the message lists them, at most ten).
class QtgMergeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The lines of the shards' files, checked (one matrix, every case once) and in case order.
std::vector<Result> read_qtg_shards(const std::vector<std::string>& files);
// The merged matrix's summary: test, matrix, cases, passed, failed, pass.
Result qtg_merge_summary(const std::vector<Result>& lines);
// The merged matrix's report: a self-contained HTML page, a row a case.
std::string qtg_matrix_report_html(const std::vector<Result>& lines);

}  // namespace caligo::emulator
