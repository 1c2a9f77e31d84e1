#pragma once

#include <CLI/CLI.hpp>

namespace caligo::cli {

// Registers `caligo ig` (a CIGI 3.3 image generator) and `caligo cigi-host` (a small CIGI host).
void add_ig_commands(CLI::App& app);

}  // namespace caligo::cli
