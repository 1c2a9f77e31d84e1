#pragma once

#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "caligo/calligraphic/projector.hpp"
#include "caligo/host/projector_link.hpp"
#include "caligo/protocol/transport.hpp"
#include "cli_support.hpp"

namespace caligo::cli {

// Registers `caligo projectord`: the emulated projector behind a TCP listener.
void add_projectord_command(CLI::App& app);
// Registers `caligo send`: the calligraphic fields sent to a projector over the protocol.
void add_send_command(CLI::App& app);

// The transport a --projector URL names, connected: tcp://HOST:PORT or usb://VVVV:PPPP (libusb).
// UsageError naming `option` when it is malformed or cannot be reached.
std::unique_ptr<protocol::Transport> open_projector(const std::string& option,
                                                    const std::string& url);

// The link's device counts (FieldLink::device_counts) added to `out`.
void add_device_counts(Json& out, const host::FieldLink& link);

// A link to each --projector URL, in channel order, in `channels` slots (null where a channel has
// none); UsageError naming the URL that does not answer. tcp:// and usb:// speak caligo's
// protocol; etherdream://HOST[:PORT] drives an Ether Dream laser DAC with the display's [dac]
// model (`display`, the --display option) and its calligraphic projector `projector`.
std::vector<std::unique_ptr<host::FieldLink>> open_projector_links(
    const std::vector<std::string>& urls, std::size_t channels, const std::string& display,
    const calligraphic::CalligraphicProjector& projector);

}  // namespace caligo::cli
