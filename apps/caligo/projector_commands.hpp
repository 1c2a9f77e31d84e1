#pragma once

#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "caligo/host/display_setup.hpp"
#include "caligo/host/projector_link.hpp"
#include "cli_support.hpp"

namespace caligo::cli {

// Registers `caligo projectord`: the emulated projector behind a TCP listener.
void add_projectord_command(CLI::App& app);
// Registers `caligo send`: the calligraphic fields sent to a projector over the protocol.
void add_send_command(CLI::App& app);

// A link to each --projector URL, in channel order, in `channels` slots (null where a channel has
// none): host::open_field_links, its errors as UsageError naming --projector (or --display).
std::vector<std::unique_ptr<host::FieldLink>> open_projector_links(
    const std::vector<std::string>& urls, std::size_t channels, const host::DisplaySetup& display);

}  // namespace caligo::cli
