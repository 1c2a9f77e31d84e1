// The verifier's report as one self-contained HTML page (no scripts, no external files): tables
// and SVG plots — threshold functions against background luminance, the CIE 1931 chromaticity
// diagram (the ICAO Annex 14 colour regions, the display gamuts, each light colour as specified,
// as shown and as measured), the delivered visibility of every light against its distance in
// each mode with the RVR marked, and the per-light energy difference between the two paths.
//
// Every plot is an <svg class="plot"> whose data-signature attribute names the colour of the band
// across its top, so that a test can find each plot in a screenshot of the page.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "caligo/core/colour.hpp"
#include "caligo/core/threshold.hpp"
#include "caligo/emulator/emulator.hpp"
#include "caligo/emulator/verifier.hpp"

namespace caligo::emulator {

struct ReportCase {
  std::string label;  // e.g. "CAT II by night"
  Verification verification;
  double background_cd_m2 = 0.0;  // the real-world horizon
  double sigma_per_m = 0.0;
};

struct ReportInput {
  std::string title = "caligo verification";
  std::string scene, display, threshold_model;
  // The curves of the first plot, by label (the models must outlive the call).
  std::vector<std::pair<std::string, const ThresholdModel*>> thresholds;
  // The gamuts of the chromaticity diagram, by label (the raster display's, a projector's).
  std::vector<std::pair<std::string, Primaries>> gamuts;
  std::vector<ReportCase> cases;
};

std::string html_report(const ReportInput& input);

// The threshold curves a report plots: FAA, ICAO, Blackwell (F = 1), and the chosen model when it
// is a custom one (labelled by its calibration).
using ReportCurves = std::vector<std::pair<std::string, std::unique_ptr<ThresholdModel>>>;
ReportCurves report_curves(const ThresholdModel& chosen);
// A report's head: the scene, the display (its profile and projector), their gamuts, the chosen
// threshold model and `curves` (which must outlive the input).
ReportInput report_input(const std::string& scene, const ThresholdModel& chosen,
                         const HybridEmulator& emulator, const ReportCurves& curves);

// `caligo check --report`: one case, the verification `v` of the emulator's frame under
// `conditions` (its RVR the case's name, its background and extinction), on report_input's head.
std::string check_report_html(const std::string& scene, const ThresholdModel& chosen,
                              const HybridEmulator& emulator, const Verification& v,
                              const Conditions& conditions);

// Text for HTML: & < > " as entities (every report's one escape).
std::string html_escape(std::string_view text);

}  // namespace caligo::emulator
