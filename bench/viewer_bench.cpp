// The raster path on the GPU against the CPU path, in the same run: one 1920 × 1200 channel of
// the default airport at CAT II by night, every light raster, rendered, mapped and dithered to
// 8-bit video — the whole frame a user waits for (the GPU's: its passes and the read-back of the
// video). Run under an X server: `xvfb-run -a build/release/bench/caligo_viewer_bench` (Mesa's
// llvmpipe renders on the CPU: the figure on a real GPU is the one an IG gets; the device
// machine's is in docs/viewer.md when a GPU was lent).
#include <cstdio>

#include <benchmark/benchmark.h>

#include "caligo/core/conditions.hpp"
#include "caligo/core/scene.hpp"
#include "caligo/core/threshold.hpp"
#include "caligo/core/time.hpp"
#include "caligo/host/hybrid_host.hpp"
#include "caligo/viewer/gl_window.hpp"
#include "caligo/viewer/gpu_raster.hpp"

namespace caligo {
namespace {

struct Fixture {
  viewer::GlWindow window{viewer::WindowOptions{64, 64, false, "caligo bench"}};
  Scene scene = default_scene();
  IcaoThreshold icao;
  raster::DisplayProfile display = [] {
    raster::DisplayProfile d = raster::default_display();
    d.width_px = 1920, d.height_px = 1200;
    return d;
  }();
  host::HybridHost host{scene, raster::display_channels(display, 1), display, std::nullopt, icao};
  Conditions conditions = [this] {
    ConditionInputs in;
    in.rvr = feet(1200.0);
    in.time = parse_iso8601("2026-12-16T23:00:00Z");
    return resolve_conditions(scene, icao, in);
  }();
  EyePoint eye = eye_on_approach(scene.runway_ends[0], Metres(0.0));
  host::HostFrame frame = host.frame(conditions, eye, 0);
  viewer::GpuRasterPath gpu{host.renderer(), host.channels()};
};

Fixture& fixture() {
  static Fixture f;
  static const bool once = [] {
    std::printf("OpenGL %s on %s\n", f.window.version().c_str(), f.window.renderer().c_str());
    return true;
  }();
  (void)once;
  return f;
}

// The eye moves by a millimetre a frame so that nothing is cached: every pass runs.
EyePoint moved(const EyePoint& eye, std::uint64_t k) {
  EyePoint e = eye;
  e.east_m += 1e-3 * static_cast<double>(k % 2);
  return e;
}

void BM_GpuRasterFrame(benchmark::State& state) {
  Fixture& f = fixture();
  const raster::RasterConditions rc = host::raster_conditions(f.conditions);
  const auto& splats = f.frame.channels[0].raster->splats;
  std::vector<std::uint8_t> video(static_cast<std::size_t>(1920) * 1200);
  std::uint64_t k = 0;
  for (auto _ : state) {
    f.gpu.render(0, moved(f.eye, k), rc, splats, k, video);
    ++k;
    benchmark::DoNotOptimize(video.data());
  }
  state.counters["lights"] = static_cast<double>(splats.size());
  state.counters["surfaces_ms"] = 1e3 * f.gpu.times().surfaces_s;
  state.counters["video_ms"] = 1e3 * f.gpu.times().video_s;
}
BENCHMARK(BM_GpuRasterFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

// The peer: the CPU raster path, the same channel, lights and dither (render_into, buffers
// reused as the frame loop does).
void BM_CpuRasterFrame(benchmark::State& state) {
  Fixture& f = fixture();
  const raster::RasterConditions rc = host::raster_conditions(f.conditions);
  const auto& lights = f.frame.channels[0].raster_lights;
  raster::ChannelFrame out = *f.frame.channels[0].raster;
  std::uint64_t k = 0;
  for (auto _ : state) {
    f.host.renderer().render_into(out, f.host.channels()[0], moved(f.eye, k), rc, lights, k);
    ++k;
    benchmark::DoNotOptimize(out.video.data());
  }
  state.counters["lights"] = static_cast<double>(lights.size());
}
BENCHMARK(BM_CpuRasterFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

// The GPU's dither pass and read-back alone (the surfaces and lights left drawn).
void BM_GpuVideoOnly(benchmark::State& state) {
  Fixture& f = fixture();
  const raster::RasterConditions rc = host::raster_conditions(f.conditions);
  f.gpu.draw_display(0, f.eye, rc, f.frame.channels[0].raster->splats);
  std::vector<std::uint8_t> video(static_cast<std::size_t>(1920) * 1200);
  std::uint64_t k = 0;
  for (auto _ : state) {
    f.gpu.video(0, k++, video);
    benchmark::DoNotOptimize(video.data());
  }
}
BENCHMARK(BM_GpuVideoOnly)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace caligo

BENCHMARK_MAIN();
