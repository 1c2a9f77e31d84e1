// The viewer's script (viewer/script.hpp): any text gives a script whose actions are in time
// order with finite values, or a ScriptError naming the line; anything else (another exception,
// a crash, a value out of range) is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "caligo/viewer/script.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const caligo::viewer::Script s = caligo::viewer::parse_script(text, "fuzz");
    double last = 0.0;
    for (const caligo::viewer::ScriptAction& a : s.actions) {
      if (!(a.t_s >= last) || !std::isfinite(a.t_s) || !std::isfinite(a.value) ||
          !std::isfinite(a.x_px) || !std::isfinite(a.y_px) || !std::isfinite(a.east_m) ||
          !std::isfinite(a.north_m) || !std::isfinite(a.up_m) || a.line < 1) {
        std::abort();
      }
      last = a.t_s;
    }
  } catch (const caligo::viewer::ScriptError&) {
  }
  return 0;
}
