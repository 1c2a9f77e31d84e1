#include "caligo/core/result.hpp"

#include <algorithm>
#include <utility>
#include <vector>

#include "caligo/core/units.hpp"

namespace caligo {
namespace {

void flatten(const Result& doc, const std::string& prefix,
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

std::string result_text(const Result& r) {
  std::vector<std::pair<std::string, std::string>> rows;
  flatten(r, "", rows);
  std::size_t width = 0;
  for (const auto& row : rows) width = std::max(width, row.first.size());
  std::string text;
  for (const auto& [key, value] : rows) {
    text += key + std::string(width + 2 - key.size(), ' ') + value + "\n";
  }
  return text;
}

}  // namespace caligo
