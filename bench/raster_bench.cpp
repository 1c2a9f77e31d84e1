// Raster video stage, against a plain float → 8-bit conversion of the same 1920 × 1200 frame
// measured in the same run (issue 5 asks: tone map + calibration + dither <= 2× that floor;
// the tone map is still to come, so this measures calibration + dither).
// Run: build/release/bench/caligo_raster_bench --benchmark_min_time=0.3
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "caligo/raster/dither.hpp"

namespace {

using namespace caligo;

struct Frame {
  static constexpr int kW = 1920, kH = 1200;
  std::vector<float> luminance = std::vector<float>(kW * kH);
  std::vector<std::uint8_t> out = std::vector<std::uint8_t>(kW * kH);
  Frame() {
    for (int y = 0; y < kH; ++y) {
      for (int x = 0; x < kW; ++x) {
        // Fog and sky from 0.05 to 15 cd/m², a smooth gradient with some structure.
        luminance[y * kW + x] =
            static_cast<float>(0.05 + 15.0 * (0.5 + 0.5 * std::sin(x * 0.003 + y * 0.002)) *
                                          (static_cast<double>(y) / kH));
      }
    }
  }
};
Frame& frame() {
  static Frame f;
  return f;
}

void BM_PlainFloatTo8bit_Floor(benchmark::State& state) {
  Frame& f = frame();
  for (auto _ : state) {
    for (std::size_t i = 0; i < f.luminance.size(); ++i) {
      const float v = f.luminance[i] * (255.0f / 20.0f) + 0.5f;
      f.out[i] = static_cast<std::uint8_t>(v > 255.0f ? 255.0f : v);
    }
    benchmark::DoNotOptimize(f.out.data());
  }
}
BENCHMARK(BM_PlainFloatTo8bit_Floor)->Unit(benchmark::kMillisecond);

void BM_CalibrationAndDither(benchmark::State& state) {
  Frame& f = frame();
  const raster::Eotf eotf = raster::default_display().eotf;
  std::uint64_t n = 0;
  for (auto _ : state) {
    raster::dither_to_8bit(f.luminance, Frame::kW, Frame::kH, eotf, n++, f.out);
    benchmark::DoNotOptimize(f.out.data());
  }
}
BENCHMARK(BM_CalibrationAndDither)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
