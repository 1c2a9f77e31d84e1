// `caligo demo`, the main job, as one library call: the scene (the default airport unless the
// settings say otherwise) on a hybrid display, the eye on the runway, at the CAT I, CAT II and
// CAT IIIa minimum RVRs (core/approach_categories.hpp) by night and by day; each case emulated
// in every drawing mode and verified, its previews (PNG), mixed composite (OpenEXR) and mixed
// fields (ILDA) written, then the HTML report and summary.json.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "caligo/core/approach_categories.hpp"
#include "caligo/core/result.hpp"
#include "caligo/host/display_setup.hpp"
#include "caligo/setup/pipeline_setup.hpp"

namespace caligo::emulator {

struct DemoCase {
  ApproachCategory category;
  StandardLighting lighting;
  [[nodiscard]] std::string label() const;  // "CAT I by night"
  [[nodiscard]] std::string slug() const;   // "cat-i-night": its files' names begin so
};
// CAT I, CAT II, CAT IIIa, each by night and then by day.
std::vector<DemoCase> demo_cases();

struct DemoOptions {
  std::string out = "caligo-demo";  // the folder written (made when missing)
  // Every case's settings but its RVR, background and eye (the threshold model, its calibration,
  // light overrides, the scene, ...).
  setup::ConditionSettings base;
  host::DisplaySetup display;
};

// Told before each case (done false) and after it (done true, with its verdict and time).
struct DemoProgress {
  std::size_t index = 0, count = 0;
  const DemoCase* c = nullptr;
  bool done = false, pass = false;
  double seconds = 0.0;
};

struct DemoRun {
  // What summary.json holds: `cases` (each the verifier's result with `case`, `rvr_set_ft`,
  // `background_cd_m2`, `files`), `pass`, `out`, `report`, `seconds`.
  Result summary;
  std::string scene, display;  // as the report names them
};
// Runs the demo. SettingError naming --out when a file cannot be written, or the setting at
// fault.
DemoRun run_demo(const DemoOptions& options,
                 const std::function<void(const DemoProgress&)>& progress = {});

// The demo's table as printed without --json: the scene and display, one row a case (RVR set, the
// RVR seen in each mode in ft, the lights on each path mixed and split, the largest energy error,
// pass or FAIL), what "RVR seen" means, and where the files are after `seconds`.
std::string demo_table_text(const DemoRun& run, double seconds);

}  // namespace caligo::emulator
