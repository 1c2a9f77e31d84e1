// A calibration file either loads into a curve that gives a finite positive threshold everywhere,
// or is refused with CalibrationError; nothing else may happen.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "caligo/core/threshold.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const caligo::CustomThreshold curve = caligo::parse_threshold_calibration(text, "fuzz.toml");
    for (double b : {1e-6, 1e-2, 1.0, 8.0, 1e4, 1e8}) {
      const double et = curve.threshold(caligo::CandelaPerM2(b)).value();
      if (!std::isfinite(et) || !(et > 0.0)) std::abort();
    }
  } catch (const caligo::CalibrationError&) {
  }
  return 0;
}
