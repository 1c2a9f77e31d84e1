#pragma once

#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "caligo/protocol/transport.hpp"

namespace caligo::cli {

// Registers `caligo projectord`: the emulated projector behind a TCP listener.
void add_projectord_command(CLI::App& app);
// Registers `caligo send`: the calligraphic fields sent to a projector over the protocol.
void add_send_command(CLI::App& app);

// The transport a --projector URL names, connected: tcp://HOST:PORT or usb://VVVV:PPPP (libusb).
// UsageError naming `option` when it is malformed or cannot be reached.
std::unique_ptr<protocol::Transport> open_projector(const std::string& option,
                                                    const std::string& url);

}  // namespace caligo::cli
