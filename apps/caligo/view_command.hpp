#pragma once

#include <CLI/CLI.hpp>

namespace caligo::cli {

// `caligo view`: the live window onto the emulated hybrid display (viewer/viewer.hpp).
void add_view_command(CLI::App& app);

}  // namespace caligo::cli
