// The emulator's results in the one vocabulary every command prints them in (core/result.hpp):
// `emulate --json`, `check --json` and `--dump-lights`, `demo`'s summary.json, `qtg vgs` and
// `qtg features`. docs/command-line.md lists the keys.
#pragma once

#include <span>

#include <array>
#include <vector>

#include "caligo/core/result.hpp"
#include "caligo/core/schedule_results.hpp"
#include "caligo/emulator/emulator.hpp"
#include "caligo/emulator/qtg.hpp"
#include "caligo/emulator/verifier.hpp"

namespace caligo::emulator {

// A frame's counts, beam use, peak and stage times, and each channel's (emulate --json).
Result emulation_result(const EmulatedFrame& frame);
// Every light the frame drew, with what its path meant to deliver (emulate --dump-lights).
Result drawn_lights_result(const EmulatedFrame& frame, const ThresholdModel& threshold);
// The verifier's verdict: each mode's farthest lights and RVR seen, energies, positions, colour.
Result verification_result(const Verification& v);
// One mode's per-light measurements (check --dump-lights).
Result measurements_result(const ModeVerification& m);
// Each mode's measurements under the mode's name (check --dump-lights, view's dump-lights).
Result lights_by_mode_result(std::span<const ModeVerification> modes);
// The farthest light seen of each kind, by the kind's name (metres; 0 where none): core's.
using caligo::farthest_result;
// The Part 60 visual ground segment test.
Result vgs_result(const VgsResult& r);
// The Part 60 feature-recognition items.
Result features_result(const std::vector<FeatureResult>& results);

}  // namespace caligo::emulator
