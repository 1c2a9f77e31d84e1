// The verifier: what the emulated display delivers, measured from its luminance alone, and
// whether all-raster, all-calligraphic and mixed drawing show the same thing.
//
// Measurement, as a photometer on the display would make it: the display once with the lights
// and once with them off (the same frame otherwise), and the knowledge of where each light was
// put and how wide its footprint is (a truncated Gaussian on both paths). The difference
// ΔL = L_on − L_off, times each pixel's solid angle, is fitted by least squares as a sum of the
// lights' footprints; a light's fitted amplitude is the illuminance it delivers at the eye.
// Lights whose footprints overlap are fitted together; a light whose amplitude the fit cannot
// separate from its neighbours' (variance inflation above 4: the noise on it doubled) is
// reported unresolved and left out of visibility decisions. Its background B_d is the lights-off
// display averaged over its footprint; its delivered visibility V_d = ΔE / E_t(B_d) with the
// threshold model the display is calibrated to; it is seen when V_d ≥ 1. A light the projector's
// firmware cut from its field is measured as what it is: not drawn, delivering nothing, unseen.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "caligo/core/lightpoint.hpp"
#include "caligo/core/threshold.hpp"
#include "caligo/emulator/emulator.hpp"

namespace caligo::emulator {

struct LightMeasurement {
  std::uint32_t id = 0;
  LightKind kind = LightKind::other;
  DisplayPath path = DisplayPath::raster;
  std::uint16_t channel = 0;
  double range_m = 0.0;
  double x_px = 0.0, y_px = 0.0;      // where its path put it (DrawnLight)
  double visibility = 0.0;            // real-world V (from the scheduler, for comparison)
  double delivered_lx = 0.0;          // measured ΔE at the eye
  double background_cd_m2 = 0.0;      // measured B_d
  double display_threshold_lx = 0.0;  // E_t(B_d)
  double display_visibility = 0.0;    // V_d = ΔE / E_t(B_d)
  double target_lx = 0.0;             // what its path meant to deliver (report only)
  // target_lx / E_t(B_d) with the background its path drew it against (report only).
  double intended_display_visibility = 0.0;
  bool clipped = false;  // beyond its path's ceiling
  bool resolved = false;
  bool seen = false;
  bool cut = false;  // cut from the field by the firmware: delivered nothing
  int group = 0;     // lights fitted together share a group number
  // Colour: the chromaticity of the fitted X, Y, Z amplitudes (the same fit on each), against
  // what the scene specifies and what the light's path meant to show.
  Chromaticity measured_colour = kD65;
  bool colour_measured = false;  // resolved, with a positive X + Y + Z
  Chromaticity specified_colour = kD65, shown_colour = kD65;
  bool in_gamut = true, colour_drawn = true;
  double colour_error_uv = 0.0;            // Δu′v′ from what its path meant to show
  double colour_specified_error_uv = 0.0;  // Δu′v′ from the scene's colour
  // Where the spot is: the centroid of the excess light found on the composite by searching
  // about the light's place in the scene (DrawnLight::scene_x_px, not the path's own placement),
  // for a light fitted alone (no other's footprint overlaps it); its distance from that place.
  bool located = false;
  double located_x_px = 0.0, located_y_px = 0.0, position_error_px = 0.0;
};

// Measures every drawn light of one channel. `lit` and `dark` are the display with and without
// the lights (the same size); std::invalid_argument when they differ or hold NaN/Inf where a
// light is.
std::vector<LightMeasurement> measure_lights(const raster::HdrFrame& lit,
                                             const raster::HdrFrame& dark,
                                             std::span<const DrawnLight> lights,
                                             const ThresholdModel& threshold);

struct ModeVerification {
  DrawMode mode = DrawMode::mixed;
  std::vector<LightMeasurement> lights;  // every channel's, by channel then drawing order
  std::array<double, kLightKindCount> farthest_seen_m{};  // 0 where none is seen
  int lights_drawn = 0, lights_seen = 0, lights_unresolved = 0;
  int lights_cut = 0;  // sent but cut by the firmware (among lights_drawn, never seen)
  int raster_lights = 0, calligraphic_lights = 0, shed_to_raster = 0;
  double beam_used_s = 0.0, beam_budget_s = 0.0;  // the busiest channel's
  bool beam_overrun = false;
  // The RVR the display shows: the farthest seen light of the instrument's kind (edge).
  double rvr_seen_m = 0.0;
};

// The spots whose place is checked: located, and seen at least this many times over threshold
// (fainter ones sit in the dither's noise).
inline constexpr double kLocatedLeastVisibility = 3.0;

// One light in two modes.
struct LightComparison {
  std::uint32_t id = 0;
  LightKind kind = LightKind::other;
  double range_m = 0.0;
  double visibility = 0.0;
  double raster_lx = 0.0, calligraphic_lx = 0.0;
  double relative_error = 0.0;  // |calligraphic − raster| / raster
  bool raster_clipped = false, calligraphic_clipped = false;
  bool compared = false;  // resolved in both, V >= 1, within both ceilings
  // Colour: Δu′v′ between the two measured chromaticities, for a light drawn in colour on both
  // paths, in both gamuts and seen well above threshold in both.
  double colour_error_uv = 0.0;
  bool colour_compared = false;
};

struct VerificationLimits {
  double energy_tolerance = 0.02;  // all-raster vs all-calligraphic, lights within both ceilings
  // Colour, for lights seen well above threshold (colour is recognised only there: ICAO Annex 14
  // App. 1, introductory note): within this Δu′v′ of what their path meant to show, and of the
  // scene's colour where the display's gamut holds it.
  double colour_tolerance_uv = 0.01;
  double colour_least_visibility = 10.0;
  // The same light on the two paths (both gamuts holding its colour): within this Δu′v′.
  double colour_path_tolerance_uv = 0.005;
  // The RVR check: the farthest seen edge light within this many edge-light spacings of the RVR.
  double rvr_spacings = 1.0;
  // Every located spot (kLocatedLeastVisibility) within this many pixels of the light's place in
  // the scene: a projector drawing elsewhere than the host means (its deflection off its model,
  // a dwell begun before the deflection settled) fails here.
  double position_tolerance_px = 0.35;
};

struct Verification {
  double rvr_set_m = 0.0;
  bool lights_govern = true;  // Allard's law sets the RVR (else the light check is not made)
  double edge_spacing_m = 60.0;
  std::vector<ModeVerification> modes;       // raster, calligraphic, mixed, split
  std::vector<LightComparison> comparisons;  // raster vs calligraphic, by light id
  int compared = 0;
  double max_energy_error = 0.0;  // over the compared lights
  // Mixed and split, each light against the single-path mode of the path it took.
  double mixed_max_energy_error = 0.0, split_max_energy_error = 0.0;
  // Colour over every mode's lights with colour drawn, seen at V_d >= colour_least_visibility.
  int colour_checked = 0;
  double colour_max_error_uv = 0.0;  // against the colour its path meant to show
  int colour_checked_in_gamut = 0;
  double colour_specified_max_error_uv = 0.0;  // in-gamut lights, against the scene's colour
  // All-raster against all-calligraphic, light by light (LightComparison::colour_compared).
  int colour_paths_compared = 0;
  double colour_paths_max_error_uv = 0.0;
  bool colour_pass = true;
  // Lights beyond the raster ceiling but within the beam's: the beam must deliver more. Shown
  // (beam_keeps_rising) only when there were such lights and none fell short; a light that fell
  // short fails the verification.
  int above_raster_ceiling = 0;
  int beam_fell_short = 0;
  bool beam_keeps_rising = false;
  bool energy_pass = false;
  // Spot positions over every mode (LightMeasurement::located, kLocatedLeastVisibility).
  int spots_located = 0;
  double max_position_error_px = 0.0;
  bool position_pass = false;
  std::array<bool, kDrawModeCount> rvr_pass{};  // by mode
  bool pass = false;
};

// Runs the four modes at these conditions and compares them; the RVR set is the conditions'
// (Conditions::rvr, the one carrier of it).
Verification verify(const HybridEmulator& emulator, const Conditions& conditions,
                    const EyePoint& eye, std::uint64_t frame_number = 0,
                    VerificationLimits limits = {});

// The same from frames already emulated at those conditions: raster, calligraphic, mixed and
// split, in that order, each with its dark frame (std::invalid_argument otherwise).
Verification verify_frames(std::span<const EmulatedFrame> frames, const ThresholdModel& threshold,
                           const Conditions& conditions, VerificationLimits limits = {});

// One mode's measurements (the frame with its dark frame).
ModeVerification verify_mode(const EmulatedFrame& frame, const ThresholdModel& threshold);

}  // namespace caligo::emulator
