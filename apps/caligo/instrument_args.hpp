// Options shared by the commands that run the RVR instrument model: the threshold function,
// the runway light intensity and step, and the instrument's options — registered on a command,
// read by caligo::setup (setup/settings.hpp).
#pragma once

#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "caligo/setup/settings.hpp"
#include "cli_support.hpp"

namespace caligo::cli {

// Options that choose the visual threshold function (--threshold or --model, --calibration,
// --field-factor, --night-switch); shared by every rvr subcommand and the pipeline.
void add_threshold_options(CLI::App& cmd, setup::ThresholdSettings& s,
                           const std::string& option_name, bool required,
                           const std::string& default_model = "icao");
// Light intensity: --light, the circuit's maximum, and --step, the step it is set to; with
// `by_circuit` --step takes a step per circuit of the scene (parse_circuit_steps).
void add_light_options(CLI::App& cmd, setup::LightSettings& s, bool required,
                       const std::string& default_light = "10000cd", bool by_circuit = false);
// --koschmieder-cutoff.
void add_instrument_options(CLI::App& cmd, setup::InstrumentSettings& s);

struct ThresholdArgs : setup::ThresholdSettings {
  void add(CLI::App& cmd, const std::string& option_name, bool required,
           const std::string& default_model = "icao") {
    add_threshold_options(cmd, *this, option_name, required, default_model);
  }
};
struct LightArgs : setup::LightSettings {
  void add(CLI::App& cmd, bool required, const std::string& default_light = "10000cd",
           bool by_circuit = false) {
    add_light_options(cmd, *this, required, default_light, by_circuit);
  }
};
struct InstrumentArgs : setup::InstrumentSettings {
  void add(CLI::App& cmd) { add_instrument_options(cmd, *this); }
};

}  // namespace caligo::cli
