#include "caligo/emulator/qtg_matrix.hpp"

#include <charconv>
#include <exception>
#include <filesystem>

#include "caligo/core/time.hpp"
#include "caligo/core/toml_reader.hpp"
#include "caligo/core/units.hpp"

namespace caligo::emulator {
namespace {

using Reader = toml_support::Reader<QtgMatrixError>;

// An axis: a non-empty array of strings, each accepted by `check` (which throws with a reason).
template <class Check>
std::vector<std::string> axis(const Reader& in, const toml::table& axes, std::string_view key,
                              std::vector<std::string> fallback, Check&& check) {
  const toml::node* node = axes.get(key);
  if (node == nullptr) return fallback;
  const toml::array* a = node->as_array();
  if (a == nullptr || a->empty()) in.fail(*node, key, "must be a non-empty array of strings");
  std::vector<std::string> out;
  for (const toml::node& item : *a) {
    const std::optional<std::string> v = item.value<std::string>();
    if (!item.is_string() || !v) in.fail(*node, key, "must be a non-empty array of strings");
    try {
      check(*v);
    } catch (const std::exception& e) {
      in.fail(item, key, "value '" + *v + "': " + e.what());
    }
    out.push_back(*v);
  }
  return out;
}

void any(const std::string&) {}

// FNV-1a, 64 bits.
std::uint64_t fnv1a(std::string_view s) {
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

std::size_t QtgMatrix::size() const {
  const std::size_t lighting = backgrounds.empty() ? times.size() : backgrounds.size();
  return scenes.size() * displays.size() * settings.size() * lighting * heights.size() *
         visibility_modes.size();
}

QtgCase QtgMatrix::at(std::size_t index) const {
  if (index >= size()) throw std::out_of_range("qtg matrix: no case " + std::to_string(index));
  QtgCase c;
  c.index = index;
  std::size_t k = index;
  const auto take = [&](const std::vector<std::string>& v) -> const std::string& {
    const std::string& s = v[k % v.size()];
    k /= v.size();
    return s;
  };
  // Fastest first.
  c.visibility_mode = take(visibility_modes);
  c.height = take(heights);
  if (!backgrounds.empty()) {
    c.background = take(backgrounds);
  } else {
    c.time = take(times);
  }
  c.setting = take(settings);
  c.display = take(displays);
  c.scene = take(scenes);
  // Scene and display files relative to the matrix's own folder, wherever the shards run from.
  const auto file = [&](const std::string& f) {
    if (f == "default" || folder.empty() || !std::filesystem::path(f).is_relative()) return f;
    return (std::filesystem::path(folder) / f).string();
  };
  c.scene_file = file(c.scene);
  c.display_file = file(c.display);
  return c;
}

QtgMatrix parse_qtg_matrix(std::string_view text, const std::string& source) {
  const Reader in(source);
  const toml::table doc = in.parse(text);
  in.refuse_unknown_keys(doc, {"format", "version", "test", "axes"});
  in.require_header(doc, "caligo.qtg-matrix");
  QtgMatrix m;
  m.test = in.string(doc, "test", "the matrix");
  if (m.test != "vgs" && m.test != "features") {
    in.fail(*doc.get("test"), "test", "must be \"vgs\" or \"features\"");
  }
  const toml::table* axes = in.optional_table(doc, "axes");
  if (axes == nullptr) throw QtgMatrixError(source + ":1: the matrix lacks its [axes] table");
  const bool vgs = m.test == "vgs";
  in.refuse_unknown_keys(*axes, {"scene", "display", "rvr", "visibility", "background", "time",
                                 "height", "visibility_mode"});
  const auto length = [](const std::string& v) { (void)parse_length(v); };
  m.scenes = axis(in, *axes, "scene", m.scenes, any);
  m.displays = axis(in, *axes, "display", m.displays, any);
  const std::string_view setting_key = vgs ? "rvr" : "visibility";
  const std::string_view other_key = vgs ? "visibility" : "rvr";
  if (const toml::node* wrong = axes->get(other_key)) {
    in.fail(*wrong, other_key,
            std::string("is not an axis of a ") + m.test + " matrix (it takes '" +
                std::string(setting_key) + "')");
  }
  m.settings = axis(in, *axes, setting_key, {vgs ? "1200ft" : "5sm"}, length);
  m.backgrounds =
      axis(in, *axes, "background", {}, [](const std::string& v) { (void)parse_luminance(v); });
  m.times = axis(in, *axes, "time", {}, [](const std::string& v) { (void)parse_iso8601(v); });
  if (!m.backgrounds.empty() && !m.times.empty()) {
    in.fail(*axes->get("time"), "time", "and 'background' are one axis: give one of them");
  }
  if (m.backgrounds.empty() && m.times.empty()) m.backgrounds = {"1e-3cd/m2"};
  if (!vgs && axes->get("height") != nullptr) {
    in.fail(*axes->get("height"), "height", "is an axis of a vgs matrix only");
  }
  m.heights = axis(in, *axes, "height", m.heights, length);
  m.visibility_modes =
      axis(in, *axes, "visibility_mode", m.visibility_modes, [](const std::string& v) {
        if (v != "rvr" && v != "flight") throw std::invalid_argument("must be rvr or flight");
      });
  // The canonical form: every axis as it expands.
  std::string canonical = m.test;
  for (const auto* a : {&m.scenes, &m.displays, &m.settings, &m.backgrounds, &m.times, &m.heights,
                        &m.visibility_modes}) {
    canonical += '\x1e';
    for (const std::string& v : *a) canonical += v + '\x1f';
  }
  m.fingerprint = fnv1a(canonical);
  if (m.size() > 1000000) throw QtgMatrixError(source + ": more than a million cases");
  return m;
}

QtgMatrix load_qtg_matrix(const std::string& path) {
  QtgMatrix m =
      parse_qtg_matrix(toml_support::read_text_file<QtgMatrixError>(path, "matrix file"), path);
  m.folder = std::filesystem::path(path).parent_path().string();
  return m;
}

Shard parse_shard(std::string_view text) {
  const std::size_t slash = text.find('/');
  const auto number = [&](std::string_view part, std::size_t& out) {
    const auto r = std::from_chars(part.data(), part.data() + part.size(), out);
    return r.ec == std::errc() && r.ptr == part.data() + part.size() && !part.empty();
  };
  Shard s;
  if (slash == std::string_view::npos || !number(text.substr(0, slash), s.index) ||
      !number(text.substr(slash + 1), s.count)) {
    throw std::invalid_argument("'" + std::string(text) + "' is not I/N (shard I of N, e.g. 2/4)");
  }
  if (s.count < 1 || s.index < 1 || s.index > s.count) {
    throw std::invalid_argument("'" + std::string(text) + "': the shard must lie in 1..N");
  }
  return s;
}

std::vector<std::size_t> shard_cases(std::size_t cases, Shard s) {
  std::vector<std::size_t> out;
  for (std::size_t k = s.index - 1; k < cases; k += s.count) out.push_back(k);
  return out;
}

}  // namespace caligo::emulator
