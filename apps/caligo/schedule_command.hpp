#pragma once

#include <CLI/CLI.hpp>

namespace caligo::cli {

// Registers `caligo schedule`: one frame of the common lightpoint scheduler.
void add_schedule_command(CLI::App& app);

}  // namespace caligo::cli
