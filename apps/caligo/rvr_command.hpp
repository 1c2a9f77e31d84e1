#pragma once

#include <CLI/CLI.hpp>

namespace caligo::cli {

// Registers `caligo rvr threshold|forward|inverse|table`.
void add_rvr_command(CLI::App& app);

}  // namespace caligo::cli
