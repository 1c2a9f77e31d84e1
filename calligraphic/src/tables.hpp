// Tables of a projector's description (the [calligraphic] and [dac] tables of a display file):
// rising (x, y) pairs, read from TOML and interpolated. Private to the calligraphic module.
#pragma once

#include <cmath>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "caligo/calligraphic/projector.hpp"
#include "caligo/core/toml_reader.hpp"

namespace caligo::calligraphic {

using Reader = toml_support::Reader<ProjectorError>;

// Linear interpolation in a rising table, the end slopes carried beyond it.
inline double interpolate(const std::vector<std::pair<double, double>>& t, double x) {
  std::size_t i = 1;
  while (i + 1 < t.size() && t[i].first < x) ++i;
  const auto& [x0, y0] = t[i - 1];
  const auto& [x1, y1] = t[i];
  return y0 + (y1 - y0) * (x - x0) / (x1 - x0);
}

inline void check_rising(const std::vector<std::pair<double, double>>& t, const char* what) {
  if (t.size() < 2) throw ProjectorError(std::string("projector: ") + what + " needs two points");
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i].first) || !std::isfinite(t[i].second) || t[i].second < 0.0 ||
        (i > 0 && !(t[i].first > t[i - 1].first && t[i].second >= t[i - 1].second))) {
      throw ProjectorError(std::string("projector: ") + what +
                           " must be finite, >= 0 and rising (first column strictly)");
    }
  }
}

inline std::vector<std::pair<double, double>> pairs(
    const Reader& in, const toml::table& t, std::string_view key,
    std::vector<std::pair<double, double>> fallback) {
  const toml::node* node = t.get(key);
  if (node == nullptr) return fallback;
  const toml::array* rows = node->as_array();
  if (rows == nullptr) in.fail(*node, key, "must be [[a, b], ...]");
  std::vector<std::pair<double, double>> out;
  for (const toml::node& row : *rows) {
    const toml::array* p = row.as_array();
    if (p == nullptr || p->size() != 2 || !p->get(0)->value<double>() ||
        !p->get(1)->value<double>()) {
      in.fail(*node, key, "must be [[a, b], ...] with two numbers a row");
    }
    out.emplace_back(*p->get(0)->value<double>(), *p->get(1)->value<double>());
  }
  return out;
}

}  // namespace caligo::calligraphic
