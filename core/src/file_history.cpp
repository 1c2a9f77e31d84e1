#include "caligo/core/file_history.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace caligo {

std::string toml_number(double v) {
  if (!std::isfinite(v)) throw std::invalid_argument("toml: a number must be finite");
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, end);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string toml_string(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
          char esc[8];
          std::snprintf(esc, sizeof esc, "\\u%04X", static_cast<unsigned>(c));
          out += esc;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string history_toml(const FileHistory& h) {
  if (h.empty()) return "";
  std::string out = "[history]\n";
  out += "baseline = " + toml_string(h.baseline) + "\n";
  out += "author = " + toml_string(h.author) + "\n";
  out += "time = " + toml_string(h.time_utc) + "\n";
  out += "changes = [";
  for (std::size_t i = 0; i < h.changes.size(); ++i) {
    out += (i == 0 ? "\n  " : ",\n  ") + toml_string(h.changes[i]);
  }
  out += h.changes.empty() ? "]\n" : ",\n]\n";
  return out;
}

}  // namespace caligo
