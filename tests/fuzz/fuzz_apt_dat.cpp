// An apt.dat is either refused with AptDatError (naming file, line and field) or read; each
// airport read either gives a scene that validates or is refused with std::invalid_argument
// naming the airport and the row's line. No other exception, no crash, no overrun.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string_view>

#include "caligo/airports/airport_scene.hpp"
#include "caligo/airports/apt_dat.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    caligo::airports::AptDatReader reader(text, "fuzz.dat");
    caligo::airports::AptAirport airport;
    // The first few airports of an input are laid out (each can be thousands of lights): the
    // reader is what the rest exercise.
    int laid_out = 0;
    while (reader.next(airport)) {
      if (airport.runways.size() > 8 || airport.features.size() > 64 || ++laid_out > 3) continue;
      try {
        const caligo::Scene scene = caligo::airports::airport_scene(airport);
        scene.validate();  // throws (and so fails) if the layout let a bad light through
        if (scene.lights.empty()) std::abort();
      } catch (const std::invalid_argument&) {
      }
    }
  } catch (const caligo::airports::AptDatError&) {
  }
  return 0;
}
