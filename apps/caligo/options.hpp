// What the commands share: exit codes, usage errors that name the option, option parsing, output
// in text or JSON, and the option sets several commands register (the conditions, the threshold,
// the lights, the instrument, the sky, the scene) over the settings caligo::setup reads.
#pragma once

#include <atomic>
#include <chrono>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "caligo/core/result.hpp"
#include "caligo/core/units.hpp"
#include "caligo/setup/display_settings.hpp"
#include "caligo/setup/frame_attributes.hpp"
#include "caligo/setup/pipeline_setup.hpp"
#include "caligo/setup/settings.hpp"

namespace caligo::cli {

// Exit codes of every subcommand (DESIGN.md, Interfaces).
inline constexpr int kExitOk = 0;
inline constexpr int kExitCheckFailed = 1;
inline constexpr int kExitBadInput = 2;

// Bad usage or bad input, with a message that already names the option or file at fault.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A check the command made failed (exit code 1); what failed has been printed.
class CheckFailed : public std::exception {
 public:
  [[nodiscard]] const char* what() const noexcept override { return "a check failed"; }
};

using Json = Result;  // core/result.hpp: the one vocabulary of results

// Parse `text`, given for `option`, with one of the core unit parsers: setup::read_setting, whose
// SettingError names the option (exit 2, as every bad input).
template <class Parser>
auto parse_option(std::string_view option, const std::string& text, Parser parser) {
  return setup::read_setting(option, text, parser);
}

// A plain number for an option whose unit is in its name (e.g. --size-arcmin): finite, > 0.
double parse_positive_number(std::string_view option, const std::string& text);

// Prints `doc` as indented JSON when `json` is set, otherwise as aligned "key  value" lines
// (nested objects flattened with dots), followed by a newline.
void print_result(const Json& doc, bool json);

// A file opened for writing, for `option` (an empty path: not opened); UsageError "OPTION: cannot
// write PATH" when it cannot be.
std::ofstream open_output(std::string_view option, const std::string& path);

// The time since it was made (s), and whether a progress line is due: at most once a second.
class Stopwatch {
 public:
  [[nodiscard]] double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  bool progress_due(bool force = false) {
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - last_ < std::chrono::seconds(1)) return false;
    last_ = now;
    return true;
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_ = start_;
};

// SIGINT and SIGTERM set the flag this returns (a long-running command polls it and ends cleanly).
const std::atomic<bool>& stop_on_signals();

// Writes `text` to `path` (UsageError naming `what` when it cannot).
inline void write_text(const std::string& path, const std::string& text, const std::string& what) {
  setup::write_setting_file(what, path, text);
}

// --- option sets ---------------------------------------------------------------------------------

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

// Adds --lat, --lon, --elevation, --pressure, --temperature, --sky, --background-model,
// --delta-t and, when `with_time`, --time.
void add_sky_options(CLI::App& cmd, setup::SkySettings& s, bool with_time = true);

using setup::sky_result;

using setup::PipelineSetup;

// Fog with height (docs/rvr-model.md, "Fog with height"): --fog-top switches it on.
void add_fog_options(CLI::App& cmd, setup::FogSettings& s);

// --scene, and --within/--of for an apt.dat's every airport around a point (`PATH:*`).
struct SceneArgs {
  std::string scene = "default";
  std::string within, of;
  void add(CLI::App& cmd, const std::string& help = "");
  [[nodiscard]] Scene load() const { return setup::load_scene_setting(scene, within, of); }
};

// The pipeline's settings (setup/pipeline_setup.hpp: resolve(), inputs()) as options.
struct ConditionArgs : setup::ConditionSettings {
  void add(CLI::App& cmd);
};

// Adds --scene, --within and --of to a command.
void add_scene_options(CLI::App& cmd, std::string& scene, std::string& within, std::string& of,
                       const std::string& help);
// The --scene option's help (every form it takes).
inline constexpr const char* kSceneHelp =
    "scene: a file (TOML, docs/scene-format.md), 'default', or an airport of an X-Plane apt.dat "
    "(.dat or .dat.gz): PATH:ICAO[:RUNWAY], or PATH:* with --within and --of (docs/apt-dat.md)";

using setup::conditions_result;  // the `conditions` object of every pipeline command

using setup::exr_condition_attributes;

// The display, the pipeline's host and the projector links (setup/display_settings.hpp).
using setup::load_display_setting;
using setup::make_pipeline_host;
using setup::open_projector_setting;
using setup::require_projector_setting;

}  // namespace caligo::cli
