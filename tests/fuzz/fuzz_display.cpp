// A display file is either refused with DisplayError or gives a profile whose EOTF and its
// inverse stay inside their ranges; no other exception, no crash.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "caligo/raster/display.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const caligo::raster::DisplayProfile p = caligo::raster::parse_display(text, "fuzz.toml");
    for (double d = 0.0; d <= 1.0; d += 0.125) {
      const double l = p.eotf.luminance(d).value();
      if (!std::isfinite(l) || l < p.eotf.black().value() || l > p.eotf.peak().value())
        std::abort();
      const double back = p.eotf.drive(caligo::CandelaPerM2(l));
      if (!(back >= 0.0 && back <= 1.0)) std::abort();
    }
  } catch (const caligo::raster::DisplayError&) {
  }
  return 0;
}
