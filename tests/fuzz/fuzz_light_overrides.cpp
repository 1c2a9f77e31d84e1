// A light-overrides file either loads — and then is written out, read back as the same overrides,
// and written again as the same bytes, and applies to the default scene or is refused naming the
// light — or is refused with LightOverridesError; nothing else may happen.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

#include "caligo/core/light_overrides.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const caligo::Scene scene = caligo::default_scene();
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const caligo::LightOverrides o = caligo::parse_light_overrides(text, "fuzz.toml");
    const std::string written = caligo::light_overrides_toml(o);
    // What the writer wrote must read back: a refusal here is a bug, not a bad input.
    const caligo::LightOverrides again = [&] {
      try {
        return caligo::parse_light_overrides(written, "again");
      } catch (const caligo::LightOverridesError&) {
        std::abort();
      }
    }();
    if (caligo::light_overrides_toml(again) != written) std::abort();
    if (again.by_kind != o.by_kind || again.by_id != o.by_id || !(again.history == o.history)) {
      std::abort();
    }
    try {
      const caligo::Scene out = caligo::apply_light_overrides(scene, o);
      if (out.lights.size() != scene.lights.size()) std::abort();
      for (const caligo::LightPoint& l : out.lights) {
        if (l.definition >= out.definitions.size()) std::abort();
      }
    } catch (const std::invalid_argument&) {
    }
  } catch (const caligo::LightOverridesError&) {
  }
  return 0;
}
