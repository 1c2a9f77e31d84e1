#pragma once

#include <array>

#include <CLI/CLI.hpp>

#include "caligo/core/lightpoint.hpp"
#include "caligo/emulator/verifier.hpp"
#include "cli_support.hpp"

namespace caligo::cli {

// `caligo emulate`: one frame of the hybrid display emulated, as OpenEXR (cd/m²) and a PNG preview.
void add_emulate_command(CLI::App& app);
// `caligo check`: the verifier — all-raster, all-calligraphic and mixed, light by light.
void add_check_command(CLI::App& app);
// `caligo demo`: the main job — an approach at CAT I, II and IIIa, by night and by day.
void add_demo_command(CLI::App& app);

// The farthest light seen per kind, by kind name (0 where none is seen): the verifier's and the
// viewer's overlay, one form.
Json farthest_json(const std::array<double, kLightKindCount>& farthest_m);
// Every light a mode measured (id, kind, path, channel, range_m, visibility, delivered_lx,
// background_cd_m2, display_threshold_lx, display_visibility, resolved, seen): `check
// --dump-lights` and the viewer's `dump-lights`, one form.
Json measurements_json(const emulator::ModeVerification& m);
// Writes `text` to `path` (UsageError naming `what` when it cannot).
void write_text(const std::string& path, const std::string& text, const std::string& what);

}  // namespace caligo::cli
