// Shared pieces of the command line: exit codes, usage errors that name the option, unit-bearing
// option parsing, and output in text or JSON.
#pragma once

#include <atomic>
#include <fstream>

#include <stdexcept>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "caligo/core/result.hpp"
#include "caligo/core/units.hpp"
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

// SIGINT and SIGTERM set the flag this returns (a long-running command polls it and ends cleanly).
const std::atomic<bool>& stop_on_signals();

}  // namespace caligo::cli
