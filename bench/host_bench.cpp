// The host frame of one channel without video (schedule + B_d under the beam + field + wire list)
// for the default airport at CAT II (1200 ft, ICAO, night) with 1 000 000 more lights 20–60 km
// away, against its first stage alone in the same run (the scheduler: the floor the rest of the
// frame adds to). Target: ≤ 1 ms a channel (issue 14).
// With the CPU raster video at 1920 × 1200 (surfaces, fog, lights, tone map, dither; by day, so
// the surfaces are lit), one thread, against the floor of writing the frame's floats once and
// converting them to 8 bits once. Target: ≤ 16.7 ms a channel (issue 14).
// Run: build/release/bench/caligo_host_bench --benchmark_min_time=0.2 --benchmark_repetitions=5
//      --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "caligo/calligraphic/projector.hpp"
#include "caligo/core/conditions.hpp"
#include "caligo/host/hybrid_host.hpp"
#include "caligo/raster/display.hpp"

namespace {

using namespace caligo;

struct Bench {
  IcaoThreshold icao;
  Scene scene = default_scene();
  raster::DisplayProfile display = raster::default_display();
  Conditions conditions;
  EyePoint approach, runway;
  std::unique_ptr<host::HybridHost> host;
  Bench() {
    std::mt19937_64 rng(777);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (std::uint32_t i = 0; i < 1000000; ++i) {  // a ring 20 to 60 km from the airport
      const double r = 20000.0 + 40000.0 * u(rng), a = 2.0 * kPi * u(rng);
      LightPoint p;
      p.id = static_cast<std::uint32_t>(scene.lights.size());
      p.definition = 0;
      p.east_m = r * std::sin(a);
      p.north_m = r * std::cos(a);
      p.axis_azimuth_deg = 360.0 * u(rng);
      scene.lights.push_back(p);
    }
    ConditionInputs in;
    in.rvr = feet(1200.0);
    in.background = kDefaultNightBackground;
    conditions = resolve_conditions(scene, icao, in);
    approach = eye_on_approach(scene.runway_ends[0], Metres(1000.0));
    runway = eye_on_approach(scene.runway_ends[0], Metres(0.0));
    const std::vector<Channel> ch = raster::display_channels(display, 1);
    host = std::make_unique<host::HybridHost>(scene, ch, display, calligraphic::default_projector(),
                                              icao);
    // The video host: a 1920 x 1200 display, by day in CAT II fog.
    video_display.height_px = 1200;
    const std::vector<Channel> vch = raster::display_channels(video_display, 1);
    video_host = std::make_unique<host::HybridHost>(scene, vch, video_display,
                                                    calligraphic::default_projector(), icao);
    in.background = CandelaPerM2(1000.0);
    day = resolve_conditions(scene, icao, in);
  }
  raster::DisplayProfile video_display = raster::default_display();
  std::unique_ptr<host::HybridHost> video_host;
  Conditions day;
};
const Bench& bench() {
  static const Bench b;
  return b;
}

void BM_ScheduleOnly_Floor(benchmark::State& state, bool on_runway) {
  const Bench& b = bench();
  const EyePoint& eye = on_runway ? b.runway : b.approach;
  for (auto _ : state) benchmark::DoNotOptimize(b.host->schedule(b.conditions, eye));
}
BENCHMARK_CAPTURE(BM_ScheduleOnly_Floor, approach_1km, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ScheduleOnly_Floor, runway, true)->Unit(benchmark::kMicrosecond);

// Frame after frame, each seeded by the one before (the frame loop's form).
void BM_HostFrame_NoVideo(benchmark::State& state, bool on_runway) {
  const Bench& b = bench();
  const EyePoint& eye = on_runway ? b.runway : b.approach;
  host::HostFrame previous = b.host->frame(b.conditions, eye, 0, nullptr, false);
  std::uint64_t n = 1;
  for (auto _ : state) {
    host::HostFrame f = b.host->frame(b.conditions, eye, n++, &previous, false);
    benchmark::DoNotOptimize(f.channels[0].display_list.data());
    previous = std::move(f);
  }
  state.counters["beam_lights"] = static_cast<double>(previous.channels[0].display_list.size());
}
BENCHMARK_CAPTURE(BM_HostFrame_NoVideo, approach_1km, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_HostFrame_NoVideo, runway, true)->Unit(benchmark::kMicrosecond);

// The floor of a video frame: every float of the frame written once, and once converted to 8 bits.
void BM_VideoFrame_Floor(benchmark::State& state) {
  const Bench& b = bench();
  const std::size_t n = static_cast<std::size_t>(b.video_display.width_px) *
                        static_cast<std::size_t>(b.video_display.height_px);
  std::vector<float> frame(n);
  std::vector<std::uint8_t> video(n);
  float level = 0.25f;
  for (auto _ : state) {
    std::fill(frame.begin(), frame.end(), level);
    for (std::size_t i = 0; i < n; ++i) {
      video[i] = static_cast<std::uint8_t>(std::min(frame[i] * 255.0f, 255.0f));
    }
    benchmark::DoNotOptimize(video.data());
    level = level < 0.9f ? level + 0.01f : 0.25f;
  }
}
BENCHMARK(BM_VideoFrame_Floor)->Unit(benchmark::kMillisecond);

// The whole frame with its video, frame after frame; the stages' medians as counters (ms).
void BM_HostFrame_Video(benchmark::State& state, bool on_runway) {
  const Bench& b = bench();
  const EyePoint& eye = on_runway ? b.runway : b.approach;
  host::HostFrame previous = b.video_host->frame(b.day, eye, 0, nullptr, true);
  host::HostFrame spare = b.video_host->frame(b.day, eye, 0, nullptr, true);
  std::uint64_t n = 1;
  std::vector<double> surfaces, lights, video;
  for (auto _ : state) {
    // As the frame loop runs: the frame before last lends this one its buffers.
    host::HostFrame f = b.video_host->frame(b.day, eye, n++, &previous, true, &spare);
    benchmark::DoNotOptimize(f.channels[0].raster->video.data());
    surfaces.push_back(f.channels[0].raster->surfaces_s);
    lights.push_back(f.channels[0].raster->lights_s);
    video.push_back(f.channels[0].raster->video_s);
    spare = std::move(previous);
    previous = std::move(f);
  }
  const auto median_ms = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : 1e3 * v[v.size() / 2];
  };
  state.counters["surfaces_ms"] = median_ms(surfaces);
  state.counters["lights_ms"] = median_ms(lights);
  state.counters["video_ms"] = median_ms(video);
}
BENCHMARK_CAPTURE(BM_HostFrame_Video, approach_1km, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_HostFrame_Video, runway, true)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
