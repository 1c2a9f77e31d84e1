// A calibration file either loads into a curve that gives a finite positive threshold everywhere,
// or is refused with CalibrationError; nothing else may happen. One that loads is written out and
// read back: the same curve, and writing that gives the same bytes (the exact round trip
// `caligo view` promises).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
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
    const std::string written = caligo::threshold_calibration_toml(curve);
    // What the writer wrote must read back: a refusal here is a bug, not a bad input.
    const caligo::CustomThreshold again = [&] {
      try {
        return caligo::parse_threshold_calibration(written, "again");
      } catch (const caligo::CalibrationError&) {
        std::abort();
      }
    }();
    if (caligo::threshold_calibration_toml(again) != written) std::abort();
    if (again.points().size() != curve.points().size()) std::abort();
    for (std::size_t i = 0; i < curve.points().size(); ++i) {
      if (again.points()[i].log10_background_cd_m2 != curve.points()[i].log10_background_cd_m2 ||
          again.points()[i].log10_threshold_lx != curve.points()[i].log10_threshold_lx) {
        std::abort();
      }
    }
    if (!(again.history() == curve.history()) || again.label() != curve.label()) std::abort();
  } catch (const caligo::CalibrationError&) {
  }
  return 0;
}
