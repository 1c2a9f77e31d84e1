// Beam ordering of one field (issue 6: 2000 points ordered in <= 0.5 ms, one thread), against
// plain nearest neighbour on the same points in the same run, and the warm start from the
// previous field's order when the lights have moved a little.
// Run: build/release/bench/caligo_calligraphic_bench --benchmark_min_time=0.3
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "caligo/calligraphic/ordering.hpp"

namespace {

using namespace caligo::calligraphic;

std::vector<Deflection> random_points(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Deflection> p(n);
  for (Deflection& d : p) d = {u(rng), u(rng)};
  return p;
}

void BM_NearestNeighbour(benchmark::State& state) {
  const CalligraphicProjector proj = default_projector();
  const BeamOrderer orderer(proj);
  const auto pts = random_points(static_cast<int>(state.range(0)), 11);
  double slew = 0.0;
  for (auto _ : state) {
    const OrderingResult r = orderer.nearest_neighbour(pts);
    slew = r.slew_s;
    benchmark::DoNotOptimize(r.order.data());
  }
  state.counters["slew_ms"] = slew * 1e3;
}
BENCHMARK(BM_NearestNeighbour)->Arg(2000)->Unit(benchmark::kMicrosecond);

void BM_OrderField(benchmark::State& state) {
  const CalligraphicProjector proj = default_projector();
  const BeamOrderer orderer(proj);
  const auto pts = random_points(static_cast<int>(state.range(0)), 11);
  double slew = 0.0;
  for (auto _ : state) {
    const OrderingResult r = orderer.order(pts);
    slew = r.slew_s;
    benchmark::DoNotOptimize(r.order.data());
  }
  state.counters["slew_ms"] = slew * 1e3;
}
BENCHMARK(BM_OrderField)->Arg(2000)->Unit(benchmark::kMicrosecond);

void BM_OrderFieldSeeded(benchmark::State& state) {
  const CalligraphicProjector proj = default_projector();
  const BeamOrderer orderer(proj);
  auto pts = random_points(static_cast<int>(state.range(0)), 11);
  const OrderingResult last = orderer.order(pts);
  std::mt19937 rng(9);
  std::normal_distribution<double> jitter(0.0, 0.002);
  for (Deflection& d : pts) d.x += jitter(rng), d.y += jitter(rng);
  double slew = 0.0;
  for (auto _ : state) {
    const OrderingResult r = orderer.order(pts, last.order);
    slew = r.slew_s;
    benchmark::DoNotOptimize(r.order.data());
  }
  state.counters["slew_ms"] = slew * 1e3;
}
BENCHMARK(BM_OrderFieldSeeded)->Arg(2000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
