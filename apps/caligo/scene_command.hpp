#pragma once

#include <CLI/CLI.hpp>

namespace caligo::cli {

// Registers `caligo scene info`: a scene's geodetic origin, its runways and their ends in the
// scene frame and on the Earth, and what it holds.
void add_scene_command(CLI::App& app);

}  // namespace caligo::cli
