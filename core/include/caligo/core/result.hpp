// A result as named values in the order a reader meets them: what a command prints with --json,
// what its text form flattens into aligned "a.b  value" lines, and what a program embedding caligo
// reads. Each module describes its own results (host/results.hpp, emulator/results.hpp), so a key
// means the same wherever it appears: keys carry their unit (`latency_p99_s`, `range_m`), and
// docs/command-line.md lists them (docs/changelog.md the ones renamed).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace caligo {

using Result = nlohmann::ordered_json;

// The text form: one aligned "key  value" line a value, nested objects flattened with dots
// ("a.b"), numbers to 7 significant digits, arrays as JSON.
std::string result_text(const Result& r);

}  // namespace caligo
