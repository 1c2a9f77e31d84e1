#include "cli_support.hpp"

#include <csignal>

#include <charconv>
#include <cmath>
#include <iostream>
#include <vector>

namespace caligo::cli {

double parse_positive_number(std::string_view option, const std::string& text) {
  double v = 0.0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || ptr != last || ptr == first) {
    throw UsageError(std::string(option) + ": '" + text + "' is not a number");
  }
  if (!std::isfinite(v) || !(v > 0.0)) {
    throw UsageError(std::string(option) + ": '" + text + "' must be finite and > 0");
  }
  return v;
}

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop = true;
}

void flatten(const Json& doc, const std::string& prefix,
             std::vector<std::pair<std::string, std::string>>& rows) {
  for (const auto& [key, value] : doc.items()) {
    const std::string name = prefix.empty() ? key : prefix + "." + key;
    if (value.is_object()) {
      flatten(value, name, rows);
    } else if (value.is_string()) {
      rows.emplace_back(name, value.get<std::string>());
    } else if (value.is_number_float()) {
      rows.emplace_back(name, format_number(value.get<double>(), 7));
    } else {
      rows.emplace_back(name, value.dump());
    }
  }
}

}  // namespace

void print_result(const Json& doc, bool json) {
  if (json) {
    std::cout << doc.dump(2) << "\n";
    return;
  }
  std::vector<std::pair<std::string, std::string>> rows;
  flatten(doc, "", rows);
  std::size_t width = 0;
  for (const auto& r : rows) width = std::max(width, r.first.size());
  for (const auto& [key, value] : rows) {
    std::cout << key << std::string(width + 2 - key.size(), ' ') << value << "\n";
  }
}

const std::atomic<bool>& stop_on_signals() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return g_stop;
}

std::ofstream open_output(std::string_view option, const std::string& path) {
  std::ofstream out;
  if (path.empty()) return out;
  out.open(path);
  if (!out) throw UsageError(std::string(option) + ": cannot write " + path);
  return out;
}

}  // namespace caligo::cli
