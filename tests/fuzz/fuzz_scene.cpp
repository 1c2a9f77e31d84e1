// A scene file is either refused with SceneError (naming file, line and key) or gives a scene
// that validates and can be scheduled; no other exception, no crash.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "caligo/core/scene.hpp"
#include "caligo/core/scheduler.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  caligo::Scene scene;
  try {
    scene = caligo::parse_scene(text, "fuzz.toml");
  } catch (const caligo::SceneError&) {
    return 0;
  }
  scene.validate();  // throws (and so fails) if the parser let a bad scene through
  if (scene.lights.size() > 200000) return 0;
  const caligo::LightpointScheduler scheduler(scene, caligo::side_by_side_channels(3));
  caligo::FrameConditions frame;
  frame.sigma = caligo::PerMetre(0.003);
  frame.eye = caligo::EyePoint{0.0, -1000.0, 20.0, 0.0, 0.0, 0.0};
  const caligo::FrameSchedule s = scheduler.schedule(frame);
  if (s.counts.raster + s.counts.calligraphic > s.counts.lights_total) std::abort();
  return 0;
}
