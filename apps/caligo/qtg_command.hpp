#pragma once

#include <CLI/CLI.hpp>

namespace caligo::cli {

// `caligo qtg vgs` and `caligo qtg features`: the FAA Part 60 visual tests (docs/qtg.md).
void add_qtg_command(CLI::App& app);

}  // namespace caligo::cli
