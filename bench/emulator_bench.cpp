// The emulated display's field: 8-bit video of 1920 × 1200 back to cd/m² through the EOTF, and
// 4000 calligraphic dwells (as the firmware's beam sequencer emits them) added as Gaussian spots
// — what `caligo emulate` does per channel and field (issue 8 asks <= 10 ms on two threads).
// Floor in the same run: a plain copy of the same float frame (the memory traffic of writing it).
// Run:
//   build/release/bench/caligo_emulator_bench --benchmark_min_time=0.2
//     --benchmark_repetitions=6 --benchmark_enable_random_interleaving=true
//     --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "caligo/calligraphic/projector.hpp"
#include "caligo/emulator/display_emulation.hpp"
#include "caligo/raster/dither.hpp"

namespace {

using namespace caligo;

constexpr int kW = 1920, kH = 1200, kPoints = 4000;

struct Field {
  calligraphic::CalligraphicProjector projector = calligraphic::default_projector();
  raster::DisplayProfile display = raster::default_display();
  std::vector<std::uint8_t> video = std::vector<std::uint8_t>(static_cast<std::size_t>(kW) * kH);
  firmware::BeamModel model = emulator::beam_model_of(projector);
  firmware::BeamSequencer sequencer{model, kPoints};
  std::span<const firmware::BeamCommand> commands;
  Field() {
    // Video: fog from 0.05 to 15 cd/m², dithered as the raster path does.
    std::vector<float> lum(video.size());
    for (int y = 0; y < kH; ++y) {
      for (int x = 0; x < kW; ++x) {
        lum[static_cast<std::size_t>(y) * kW + x] =
            static_cast<float>(0.05 + 15.0 * (0.5 + 0.5 * std::sin(x * 0.003 + y * 0.002)) *
                                          (static_cast<double>(y) / kH));
      }
    }
    raster::dither_to_8bit(lum, kW, kH, display.eotf, 0, video);
    // 4000 lights in rows across the lower half of the channel, drawn in row order at codes over
    // the whole range: a calligraphic-only field (the whole 1/60 s its budget).
    std::vector<protocol::WirePoint> list;
    std::mt19937 rng(3);
    // Codes of exponent 0..10: up to 2^11 times the projector's least energy (dwells under a
    // microsecond at full current), as runway lights at a few hundred metres need.
    std::uniform_int_distribution<int> code(0, (11 << 11) - 1);
    for (int i = 0; i < kPoints; ++i) {
      const int row = i / 100, col = i % 100;
      const auto x = static_cast<std::int16_t>(-15000 + 300 * (row % 2 ? 99 - col : col));
      const auto y = static_cast<std::int16_t>(-2000 - 700 * row);
      list.push_back({x, y, static_cast<std::uint16_t>(code(rng)), false});
    }
    commands = sequencer.sequence(list, 16666667);
  }
};

Field& field() {
  static Field f;
  return f;
}

void BM_EmulateField(benchmark::State& state) {
  Field& f = field();
  const int threads = static_cast<int>(state.range(0));
  const emulator::VideoDecoder decoder(f.display.eotf);
  const emulator::BeamEmulator beam(f.projector, kW, kH, 60.0, 38.58);
  raster::HdrFrame composite(kW, kH, 60.0, 38.58);
  std::size_t lit = 0;
  for (auto _ : state) {
    decoder.decode(f.video, composite.luminance(), threads);
    const emulator::BeamFieldReport r =
        beam.accumulate(f.commands, f.sequencer, 1.0 / 60.0, composite);
    lit = r.points;
    benchmark::DoNotOptimize(composite.luminance().data());
  }
  state.counters["points"] = static_cast<double>(lit);
  state.counters["overrun"] = f.sequencer.overrun() ? 1 : 0;
}
BENCHMARK(BM_EmulateField)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond);

// The beam alone: 4000 spots.
void BM_BeamSpots(benchmark::State& state) {
  Field& f = field();
  const emulator::BeamEmulator beam(f.projector, kW, kH, 60.0, 38.58);
  raster::HdrFrame composite(kW, kH, 60.0, 38.58);
  composite.fill(CandelaPerM2(0.0));
  for (auto _ : state) {
    beam.accumulate(f.commands, f.sequencer, 1.0 / 60.0, composite);
    benchmark::DoNotOptimize(composite.luminance().data());
  }
}
BENCHMARK(BM_BeamSpots)->Unit(benchmark::kMillisecond);

// Floor: copy the same float frame.
void BM_FloorCopyFloatFrame(benchmark::State& state) {
  std::vector<float> a(static_cast<std::size_t>(kW) * kH, 1.0f), b(a.size());
  for (auto _ : state) {
    std::memcpy(b.data(), a.data(), a.size() * sizeof(float));
    benchmark::DoNotOptimize(b.data());
  }
}
BENCHMARK(BM_FloorCopyFloatFrame)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
