// What a refinement file was made from and when: the `[history]` table a threshold calibration
// (docs/threshold-calibration.md) and a light-overrides file (docs/light-overrides.md) carry,
// and the exact number and string forms both writers use (so that save → load → save gives the
// same bytes).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "caligo/core/toml_reader.hpp"

namespace caligo {

struct FileHistory {
  std::string baseline;              // what the file was made from ("icao", a file name, ...)
  std::string author;                // who made it (free text)
  std::string time_utc;              // when, ISO 8601 UTC
  std::vector<std::string> changes;  // what changed, one entry an edit, oldest first
  [[nodiscard]] bool empty() const {
    return baseline.empty() && author.empty() && time_utc.empty() && changes.empty();
  }
  friend bool operator==(const FileHistory&, const FileHistory&) = default;
};

// The shortest decimal that reads back as the same double (std::to_chars), TOML-valid (a
// decimal point or exponent always present: 20000 -> 20000.0).
std::string toml_number(double v);
// A TOML basic string, quoted, with ", \ and control characters escaped.
std::string toml_string(std::string_view s);
// The `[history]` table's text (empty when the history is).
std::string history_toml(const FileHistory& h);

// The `[history]` table of a parsed document (absent: an empty history); unknown keys refused.
template <class Error>
FileHistory read_history(const toml_support::Reader<Error>& in, const toml::table& doc) {
  FileHistory h;
  const toml::table* t = in.optional_table(doc, "history");
  if (t == nullptr) return h;
  in.refuse_unknown_keys(*t, {"baseline", "author", "time", "changes"});
  h.baseline = in.optional_string(*t, "baseline").value_or("");
  h.author = in.optional_string(*t, "author").value_or("");
  h.time_utc = in.optional_string(*t, "time").value_or("");
  if (const toml::node* c = t->get("changes")) {
    const toml::array* a = c->as_array();
    if (a == nullptr) in.fail(*c, "changes", "must be an array of strings");
    for (const toml::node& e : *a) {
      if (!e.is_string()) in.fail(*c, "changes", "must be an array of strings");
      h.changes.push_back(*e.value<std::string>());
    }
  }
  return h;
}

}  // namespace caligo
