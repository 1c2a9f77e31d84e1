#include "caligo/core/light_overrides.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <vector>

#include "caligo/core/toml_reader.hpp"

namespace caligo {
namespace {

using Reader = toml_support::Reader<LightOverridesError>;

// A [kind.KIND] table's properties, or (`light`) a [[light]] table's, which also holds its id.
LightProperties read_properties(const Reader& in, const toml::table& t, bool light) {
  if (light) {
    in.refuse_unknown_keys(
        t, {"id", "intensity_cd", "lens_diameter_m", "beam_horizontal_deg", "beam_vertical_deg"});
  } else {
    in.refuse_unknown_keys(
        t, {"intensity_cd", "lens_diameter_m", "beam_horizontal_deg", "beam_vertical_deg"});
  }
  LightProperties p;
  const auto positive = [&](std::string_view key, double hi) -> std::optional<double> {
    const std::optional<double> v = in.optional_number(t, key);
    if (v && !(*v > 0.0 && *v <= hi)) {
      in.fail(*t.get(key), key, "must lie in (0, " + toml_number(hi) + "]");
    }
    return v;
  };
  p.intensity_cd = positive("intensity_cd", 1e7);
  p.lens_diameter_m = positive("lens_diameter_m", 10.0);
  p.beam_horizontal_deg = positive("beam_horizontal_deg", 89.0);
  p.beam_vertical_deg = positive("beam_vertical_deg", 89.0);
  return p;
}

std::string properties_toml(const LightProperties& p) {
  std::string out;
  if (p.intensity_cd) out += "intensity_cd = " + toml_number(*p.intensity_cd) + "\n";
  if (p.lens_diameter_m) out += "lens_diameter_m = " + toml_number(*p.lens_diameter_m) + "\n";
  if (p.beam_horizontal_deg) {
    out += "beam_horizontal_deg = " + toml_number(*p.beam_horizontal_deg) + "\n";
  }
  if (p.beam_vertical_deg) {
    out += "beam_vertical_deg = " + toml_number(*p.beam_vertical_deg) + "\n";
  }
  return out;
}

LightDefinition with(const LightDefinition& d, const LightProperties& p) {
  LightDefinition out = d;
  if (p.intensity_cd) out.intensity = Candela(*p.intensity_cd);
  if (p.lens_diameter_m) out.lens_diameter = Metres(*p.lens_diameter_m);
  if (p.beam_horizontal_deg) {
    const double k = *p.beam_horizontal_deg / d.beam.main_horizontal_deg;
    out.beam.main_horizontal_deg = *p.beam_horizontal_deg;
    out.beam.half_horizontal_deg = d.beam.half_horizontal_deg * k;
    out.beam.tenth_horizontal_deg = d.beam.tenth_horizontal_deg * k;
  }
  if (p.beam_vertical_deg) {
    const double k = *p.beam_vertical_deg / d.beam.main_vertical_deg;
    out.beam.main_vertical_deg = *p.beam_vertical_deg;
    out.beam.half_vertical_deg = d.beam.half_vertical_deg * k;
    out.beam.tenth_vertical_deg = d.beam.tenth_vertical_deg * k;
  }
  return out;
}

}  // namespace

void LightProperties::merge(const LightProperties& o) {
  if (o.intensity_cd) intensity_cd = o.intensity_cd;
  if (o.lens_diameter_m) lens_diameter_m = o.lens_diameter_m;
  if (o.beam_horizontal_deg) beam_horizontal_deg = o.beam_horizontal_deg;
  if (o.beam_vertical_deg) beam_vertical_deg = o.beam_vertical_deg;
}

LightProperties LightOverrides::of(LightKind kind, std::uint32_t id) const {
  LightProperties p;
  if (const auto k = by_kind.find(kind); k != by_kind.end()) p.merge(k->second);
  if (const auto l = by_id.find(id); l != by_id.end()) p.merge(l->second);
  return p;
}

Scene apply_light_overrides(const Scene& scene, const LightOverrides& o) {
  if (o.empty()) return scene;
  for (const auto& [id, p] : o.by_id) {
    const bool found = std::any_of(scene.lights.begin(), scene.lights.end(),
                                   [id = id](const LightPoint& l) { return l.id == id; });
    if (!found) {
      throw std::invalid_argument("light overrides: the scene has no light " + std::to_string(id));
    }
  }
  Scene out = scene;
  // One new definition per (original definition, properties), in the order first needed.
  std::vector<std::pair<std::uint32_t, LightProperties>> made;
  const auto refined = [&](std::uint32_t definition, const LightProperties& p,
                           const std::string& who) {
    std::size_t k = 0;
    while (k < made.size() && !(made[k].first == definition && made[k].second == p)) ++k;
    if (k == made.size()) {
      LightDefinition d = with(scene.definitions.at(definition), p);
      d.name += " (refined)";
      try {
        d.validate();
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("light overrides: " + who + ": " + e.what());
      }
      out.definitions.push_back(std::move(d));
      made.emplace_back(definition, p);
    }
    return static_cast<std::uint32_t>(scene.definitions.size() + k);
  };
  for (LightPoint& l : out.lights) {
    const LightProperties p = o.of(l.kind, l.id);
    if (p.empty()) continue;
    l.definition =
        refined(l.definition, p, std::string(to_string(l.kind)) + " light " + std::to_string(l.id));
  }
  // The RVR instrument assumes each end's edge lights as their kind is set (not one light's
  // own): it follows a refined edge rating.
  if (const auto edge = o.by_kind.find(LightKind::edge); edge != o.by_kind.end()) {
    for (RunwayEnd& end : out.runway_ends) {
      if (end.edge_definition) {
        end.edge_definition = refined(*end.edge_definition, edge->second, "edge lights");
      }
    }
  }
  return out;
}

LightOverrides parse_light_overrides(std::string_view text, const std::string& source) {
  const Reader in(source);
  const toml::table doc = in.parse(text);
  in.refuse_unknown_keys(doc, {"format", "version", "history", "kind", "light"});
  in.require_header(doc, "caligo.light-overrides");
  LightOverrides o;
  o.history = read_history(in, doc);
  if (const toml::table* kinds = in.optional_table(doc, "kind")) {
    for (const auto& [key, node] : *kinds) {
      const toml::table* t = node.as_table();
      if (t == nullptr)
        in.fail(node, key.str(), "must be a table [kind." + std::string(key.str()) + "]");
      LightKind kind{};
      try {
        kind = parse_light_kind(key.str());
      } catch (const std::invalid_argument& e) {
        in.fail(node, key.str(), e.what());
      }
      o.by_kind[kind] = read_properties(in, *t, false);
    }
  }
  in.each_table(doc, "light", [&](const toml::table& t) {
    const std::string context = "[[light]] " + std::to_string(o.by_id.size() + 1);
    const double id = in.number(t, "id", context);
    if (!(id >= 0.0 && id <= 4294967295.0 && id == std::floor(id))) {
      in.fail(*t.get("id"), "id", "must be a light id (a whole number 0..4294967295)");
    }
    const auto key = static_cast<std::uint32_t>(id);
    if (o.by_id.count(key) != 0) in.fail(*t.get("id"), "id", "is given twice");
    o.by_id[key] = read_properties(in, t, true);
  });
  return o;
}

LightOverrides load_light_overrides(const std::string& path) {
  return parse_light_overrides(
      toml_support::read_text_file<LightOverridesError>(path, "light-overrides file"), path);
}

std::string light_overrides_toml(const LightOverrides& o) {
  std::string out = "format = \"caligo.light-overrides\"\nversion = 1\n";
  if (!o.history.empty()) out += "\n" + history_toml(o.history);
  // Kinds by name, so that the order does not depend on the enum's.
  std::vector<std::pair<std::string, const LightProperties*>> kinds;
  for (const auto& [k, p] : o.by_kind) kinds.emplace_back(std::string(to_string(k)), &p);
  std::sort(kinds.begin(), kinds.end());
  for (const auto& [name, p] : kinds) out += "\n[kind." + name + "]\n" + properties_toml(*p);
  for (const auto& [id, p] : o.by_id) {
    out += "\n[[light]]\nid = " + std::to_string(id) + "\n" + properties_toml(p);
  }
  return out;
}

}  // namespace caligo
