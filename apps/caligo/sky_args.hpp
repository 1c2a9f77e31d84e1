// Options that place an observer under a real sky: shared by `caligo sky` and by the rvr
// subcommands that take --lat/--lon/--time/--sky in place of --background.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "caligo/setup/settings.hpp"
#include "cli_support.hpp"

namespace caligo::cli {

// Adds --lat, --lon, --elevation, --pressure, --temperature, --sky, --background-model,
// --delta-t and, when `with_time`, --time.
void add_sky_options(CLI::App& cmd, setup::SkySettings& s, bool with_time = true);

struct SkyArgs : setup::SkySettings {
  void add(CLI::App& cmd, bool with_time = true) { add_sky_options(cmd, *this, with_time); }
};

// The documented JSON fields of a sky evaluation.
inline Json sky_json(const SkyState& s) {
  return setup::sky_result(s);
}

}  // namespace caligo::cli
