#pragma once

#include <CLI/CLI.hpp>

namespace caligo::cli {

// Registers `caligo projectord`: the emulated projector behind a TCP listener.
void add_projectord_command(CLI::App& app);
// Registers `caligo send`: the calligraphic fields sent to a projector over the protocol.
void add_send_command(CLI::App& app);

}  // namespace caligo::cli
