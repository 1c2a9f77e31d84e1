#pragma once

#include <CLI/CLI.hpp>

namespace caligo::cli {

// Registers `caligo run`: the real-time frame loop (docs/command-line.md, docs/timeline.md).
void add_run_command(CLI::App& app);

}  // namespace caligo::cli
