// The frame loop's inputs: the condition timeline (TOML), the trajectory (CSV) and the light
// steps per circuit. Each returns a valid value or throws its own error naming the problem;
// anything else (another exception, a crash, a value out of range) is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "caligo/core/instrument.hpp"
#include "caligo/host/timeline.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const caligo::host::ConditionTimeline t = caligo::host::ConditionTimeline::parse(text, "fuzz");
    if (const auto s = t.light_step(0.0); s && (*s < 1 || *s > 5)) std::abort();
  } catch (const caligo::host::TimelineError&) {
  }
  try {
    const caligo::host::Trajectory t = caligo::host::Trajectory::parse_csv(text, "fuzz");
    const caligo::EyePoint e = t.at(t.duration_s() / 2.0);
    if (!std::isfinite(e.east_m) || !std::isfinite(e.north_m) || !std::isfinite(e.up_m)) {
      std::abort();
    }
  } catch (const caligo::host::TimelineError&) {
  }
  try {
    const caligo::CircuitSteps s =
        caligo::parse_circuit_steps(text, {"edge", "approach", "reil", "centreline", "tdz"});
    for (int c = 0; c < caligo::CircuitSteps::kCircuits; ++c) {
      if (s.of(c) < 1 || s.of(c) > 5) std::abort();
    }
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
