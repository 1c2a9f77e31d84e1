// Core instrument-model costs. Floor: Koschmieder's range (one log and one divide). The Allard
// solve and the full inverse are stated as multiples of it; run with
//   build/release/bench/caligo_core_bench --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "caligo/core/atmosphere.hpp"
#include "caligo/core/illumination.hpp"
#include "caligo/core/instrument.hpp"
#include "caligo/core/threshold.hpp"

namespace {

using namespace caligo;

// A spread of conditions so no branch predictor or cache makes one case look free.
struct Inputs {
  std::vector<double> sigma, intensity, background;
  Inputs() {
    for (int k = 0; k < 1024; ++k) {
      sigma.push_back(1e-4 * (1.0 + 7.0 * ((k * 37) % 1024) / 1024.0) * (1 + k % 50));
      intensity.push_back(20.0 + 30.0 * ((k * 101) % 1024));
      background.push_back(1e-4 * std::pow(10.0, 8.5 * ((k * 13) % 1024) / 1024.0));
    }
  }
};
const Inputs& inputs() {
  static const Inputs in;
  return in;
}

void BM_KoschmiederRange_Floor(benchmark::State& state) {
  const Inputs& in = inputs();
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(koschmieder_range(PerMetre(in.sigma[k++ & 1023])));
  }
}
BENCHMARK(BM_KoschmiederRange_Floor);

void BM_AllardRange(benchmark::State& state) {
  const Inputs& in = inputs();
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t i = k++ & 1023;
    benchmark::DoNotOptimize(
        allard_range(Candela(in.intensity[i]), PerMetre(in.sigma[i]), Lux(8e-7)));
  }
}
BENCHMARK(BM_AllardRange);

void BM_IcaoThreshold(benchmark::State& state) {
  const Inputs& in = inputs();
  const IcaoThreshold icao;
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(icao.threshold(CandelaPerM2(in.background[k++ & 1023])));
  }
}
BENCHMARK(BM_IcaoThreshold);

void BM_CustomThreshold(benchmark::State& state) {
  const Inputs& in = inputs();
  const CustomThreshold custom({{-4.0, -6.0}, {0.0, -5.9}, {1.0, -5.5}, {3.0, -4.2}, {4.5, -3.2}});
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(custom.threshold(CandelaPerM2(in.background[k++ & 1023])));
  }
}
BENCHMARK(BM_CustomThreshold);

void BM_InstrumentForward(benchmark::State& state) {
  const Inputs& in = inputs();
  const IcaoThreshold icao;
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t i = k++ & 1023;
    benchmark::DoNotOptimize(instrument_rvr(PerMetre(in.sigma[i]), CandelaPerM2(in.background[i]),
                                            Candela(in.intensity[i]), icao));
  }
}
BENCHMARK(BM_InstrumentForward);

void BM_InstrumentInverse(benchmark::State& state) {
  const Inputs& in = inputs();
  const IcaoThreshold icao;
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t i = k++ & 1023;
    benchmark::DoNotOptimize(extinction_for_rvr(
        Metres(3.0 / in.sigma[i]), CandelaPerM2(in.background[i]), Candela(in.intensity[i]), icao));
  }
}
BENCHMARK(BM_InstrumentInverse);

// One full sky: sun and moon ephemeris, topocentric places, refraction, illuminance and the
// background luminance. Issue 3 asks for <= 20 µs so that it can run every frame.
void BM_EvaluateSky(benchmark::State& state) {
  const Observer zurich{47.45, 8.56, Metres(430.0)};
  const double t0 = parse_iso8601("2026-12-13T15:00:00Z").unix_seconds;
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        evaluate_sky(UtcTime{t0 + 17.0 * static_cast<double>(k++ & 1023)}, zurich));
  }
}
BENCHMARK(BM_EvaluateSky);

}  // namespace

BENCHMARK_MAIN();
