// The FAA Part 60 visual tests on the emulated display (docs/qtg.md): what a qualification test
// guide's visual ground segment and feature-recognition pages ask, measured as the verifier
// measures every light — from the display's luminance alone — in each drawing mode.
//
// Visual ground segment (14 CFR Part 60 Appendix A, Table A2A, visual system: the VGS at 100 ft
// wheel height on the glide slope, RVR 1000 or 1200 ft): the segment computed from the aircraft's
// geometry and the model world (core/approach.hpp); the display passes in a mode when
//   near end: every light in the segment's nearer half that the model world shows visible
//     (V >= 1) is seen on the display;
//   far end: the farthest light seen ahead lies within ±20 % of the computed segment's length of
//     the computed far end.
// Feature recognition (Table A3C item 2, and A3B): from each item's distance on the extended
// 3° glide slope, the item's lights seen. A light far away falls within a pixel of its
// neighbours: the verifier then fits them as one group and cannot tell one light's share, so an
// item is seen when one of its lights is seen alone or a fitted group of its lights delivers at
// least threshold together (V_d of the group's summed ΔE >= 1), as the eye sees lights that
// coalesce.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "caligo/core/approach.hpp"
#include "caligo/emulator/emulator.hpp"
#include "caligo/emulator/verifier.hpp"

namespace caligo::emulator {

// The modes a QTG page reports: raster, calligraphic, mixed.
inline constexpr DrawMode kQtgModes[] = {DrawMode::raster, DrawMode::calligraphic, DrawMode::mixed};
inline constexpr std::size_t kQtgModeCount = 3;

// The display's channel for the approach: one channel of `display_channel`'s size and fields
// of view looking along the body axis, its lower edge on the cockpit cut-off line (so the nose
// hides what it would).
Channel cockpit_channel(const Channel& display_channel, const AircraftGeometry& aircraft);

struct VgsLight {
  std::uint32_t id = 0;
  LightKind kind = LightKind::other;
  double ahead_m = 0.0;  // ground distance ahead of the eye, along the runway
  double lateral_m = 0.0, height_m = 0.0;
  double visibility = 0.0;  // the model world's V (0 when the display was not asked to draw it)
  bool in_segment = false, computed_visible = false;
  std::array<bool, kQtgModeCount> seen{};  // by kQtgModes
};

struct VgsModeResult {
  DrawMode mode = DrawMode::mixed;
  int lights_seen_in_segment = 0;
  int near_end_lights = 0, near_end_seen = 0;  // computed visible in the nearer half; of those seen
  double far_end_seen_m = 0.0;                 // farthest seen light ahead of the eye (0: none)
  bool near_pass = false, far_pass = false, pass = false;
  ModeVerification verification;
};

struct VgsOptions {
  double far_tolerance = 0.2;  // of the computed segment's length
};

struct VgsResult {
  ApproachPosition position;
  VisualGroundSegment segment;
  double far_tolerance_m = 0.0;
  int lights_in_segment = 0, computed_visible_in_segment = 0;
  std::vector<VgsLight> lights;  // in the segment, or seen in any mode; by distance ahead
  std::array<VgsModeResult, kQtgModeCount> modes;
  bool pass = false;
};

// The VGS test at `position` under `conditions` on `emulator` (whose channels are the cockpit's).
VgsResult run_vgs(const HybridEmulator& emulator, const Scene& scene, const Conditions& conditions,
                  const ApproachPosition& position, const InstrumentOptions& instrument = {},
                  VgsOptions options = {});

// The VGS page as a self-contained HTML page: the side view (eye, cut-off line, glide slope, the
// computed segment, each light and whether each mode showed it; heights exaggerated) and the
// table of the modes' results.
std::string vgs_report_html(const VgsResult& r, const std::string& title);

// One feature-recognition item of Table A3C item 2.
struct FeatureItem {
  std::string item;         // "2.a"
  std::string description;  // what must be visible
  double distance_m = 0.0;  // from the threshold along the extended 3° glide slope
  std::vector<LightKind> kinds;
};
// Items 2.a (runway definition, strobes, approach and edge lights, 5 sm), 2.b (VASI/PAPI, 5 sm),
// 2.d (centreline, 3 sm), 2.e (threshold and touchdown zone, 2 sm); 2.c (VASI/PAPI at 3 sm, the
// lower levels' figure) and 2.f (markings in the landing lights) are left out (docs/qtg.md).
std::vector<FeatureItem> part60_feature_items();

struct FeatureModeResult {
  DrawMode mode = DrawMode::mixed;
  int lights_seen = 0;           // of the item's kinds, seen alone
  int groups_seen = 0;           // fitted groups of them seen together
  double best_visibility = 0.0;  // the largest V_d of a light or group of the item's kinds
  bool seen = false;
};

struct FeatureResult {
  FeatureItem item;
  EyePoint eye;
  int lights_in_scene = 0;  // of the item's kinds (0: not applicable here)
  bool applicable = false;
  std::array<FeatureModeResult, kQtgModeCount> modes;
  bool pass = false;  // applicable and seen in every mode
};

// Each item from its distance, the eye on the glide path (core/view.hpp's eye_on_approach) of
// the conditions' runway end.
std::vector<FeatureResult> run_features(const HybridEmulator& emulator, const Scene& scene,
                                        const Conditions& conditions,
                                        const std::vector<FeatureItem>& items);

}  // namespace caligo::emulator
