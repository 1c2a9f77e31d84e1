// Light properties refined at run time (the paper's light-property tool, its Fig. 8): the candela
// rating, lens size and beam spreads of the lights of a kind, or of one light by id, over what the
// scene gives them. Saved and loaded as a light-overrides TOML (docs/light-overrides.md) so that a
// refinement made in `caligo view` reproduces exactly in every pipeline command
// (`--light-overrides F`).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "caligo/core/file_history.hpp"
#include "caligo/core/lightpoint.hpp"
#include "caligo/core/scene.hpp"

namespace caligo {

class LightOverridesError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What is set differs from the scene's definition; what is not stays.
struct LightProperties {
  std::optional<double> intensity_cd;     // the rated main-beam intensity at step 5 (> 0)
  std::optional<double> lens_diameter_m;  // (> 0)
  // The main beam's half-angles (degrees); the 50 % and 10 % curves scale with them, so the
  // pattern keeps its shape.
  std::optional<double> beam_horizontal_deg, beam_vertical_deg;
  [[nodiscard]] bool empty() const {
    return !intensity_cd && !lens_diameter_m && !beam_horizontal_deg && !beam_vertical_deg;
  }
  // `other`'s settings over these.
  void merge(const LightProperties& other);
  friend bool operator==(const LightProperties&, const LightProperties&) = default;
};

struct LightOverrides {
  std::map<LightKind, LightProperties> by_kind;
  std::map<std::uint32_t, LightProperties> by_id;  // over the kind's
  FileHistory history;
  [[nodiscard]] bool empty() const { return by_kind.empty() && by_id.empty(); }
  // The properties a light of `kind` and `id` gets (its kind's, then its own over them).
  [[nodiscard]] LightProperties of(LightKind kind, std::uint32_t id) const;
};

// The scene with the overrides applied: each light that one reaches gets a definition of its own
// (shared by the lights with the same original definition and the same properties), the others
// keep theirs. std::invalid_argument when a value makes a definition invalid (naming the kind or
// light) or an id is not one of the scene's lights.
Scene apply_light_overrides(const Scene& scene, const LightOverrides& overrides);

// The file: errors "file:line: key ..." (LightOverridesError).
LightOverrides parse_light_overrides(std::string_view toml_text, const std::string& source_name);
LightOverrides load_light_overrides(const std::string& path);
// The file's text, in a fixed order (kinds by name, lights by id), numbers in their shortest exact
// form: parse → write gives back the bytes written.
std::string light_overrides_toml(const LightOverrides& overrides);

}  // namespace caligo
