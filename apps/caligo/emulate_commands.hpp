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

// Writes `text` to `path` (UsageError naming `what` when it cannot).
void write_text(const std::string& path, const std::string& text, const std::string& what);

}  // namespace caligo::cli
