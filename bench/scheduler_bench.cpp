// Scheduler cost, each figure against a peer measured in the same run:
//  - a full evaluation of 1 000 000 lights in one channel vs a plain read of the same light arrays
//    (the memory floor): the ratio should stay <= 3;
//  - the default airport at CAT II RVR, alone and with 1 000 000 more lights more than 20 km away:
//    the far lights should add less than 50 % (the grid keeps them out of the frame's work).
// Run: build/release/bench/caligo_scheduler_bench --benchmark_min_time=0.5
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "caligo/core/conditions.hpp"
#include "caligo/core/scheduler.hpp"

namespace {

using namespace caligo;

// 1e6 lights spread through the view of one channel looking north, within 600 m, one definition
// (20000 cd, as the approach lights). Night, sigma for MOR 900 m. Beams either all round (a
// general lights database: taxiway, apron, obstruction and city lights face every way) or all
// within ±60° of the eye (a stress case: a quarter of the million is then drawn).
struct Field {
  Scene scene;
  FrameConditions frame;
  explicit Field(double beam_spread_deg) {
    LightDefinition d;
    d.name = "field";
    d.intensity = Candela(20000.0);
    scene.definitions.push_back(d);
    std::mt19937_64 rng(12345);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    scene.lights.reserve(1000000);
    for (std::uint32_t i = 0; i < 1000000; ++i) {
      const double range = 20.0 + 580.0 * std::sqrt(u(rng));
      const double az = (u(rng) - 0.5) * 56.0 * kPi / 180.0;  // inside the 60° channel
      LightPoint p;
      p.id = i;
      p.east_m = range * std::sin(az);
      p.north_m = range * std::cos(az);
      p.up_m = -(5.0 + 10.0 * u(rng));  // below the eye, inside the 36° vertical field
      p.axis_azimuth_deg = 180.0 + (u(rng) - 0.5) * beam_spread_deg;
      scene.lights.push_back(p);
    }
    frame.sigma = extinction_from_mor(Metres(900.0));
    frame.threshold = Lux(8e-7);
    frame.eye = EyePoint{0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  }
};
const Field& field(bool facing) {
  static const Field all_round(360.0), toward_eye(120.0);
  return facing ? toward_eye : all_round;
}
const LightpointScheduler& field_scheduler(bool facing) {
  static const LightpointScheduler all_round(field(false).scene, side_by_side_channels(1));
  static const LightpointScheduler toward_eye(field(true).scene, side_by_side_channels(1));
  return facing ? toward_eye : all_round;
}

void BM_MillionLights_PlainRead_Floor(benchmark::State& state) {
  const LightpointScheduler& s = field_scheduler(false);
  for (auto _ : state) benchmark::DoNotOptimize(s.read_all_light_arrays());
  state.SetItemsProcessed(state.iterations() * 1000000);
}
BENCHMARK(BM_MillionLights_PlainRead_Floor)->Unit(benchmark::kMillisecond);

void full_evaluation(benchmark::State& state, bool facing) {
  const LightpointScheduler& s = field_scheduler(facing);
  FrameSchedule last;  // reused frame to frame, as a frame loop does
  for (auto _ : state) {
    s.schedule_into(field(facing).frame, last);
    benchmark::DoNotOptimize(last.counts.visible);
  }
  state.counters["evaluated"] = last.counts.evaluated;
  state.counters["in_view"] = last.counts.in_view;
  state.counters["drawn"] = last.counts.raster + last.counts.calligraphic;
  state.SetItemsProcessed(state.iterations() * 1000000);
}
void BM_MillionLights_FullEvaluation_BeamsAllRound(benchmark::State& state) {
  full_evaluation(state, false);
}
BENCHMARK(BM_MillionLights_FullEvaluation_BeamsAllRound)->Unit(benchmark::kMillisecond);
void BM_MillionLights_FullEvaluation_BeamsTowardEye(benchmark::State& state) {
  full_evaluation(state, true);
}
BENCHMARK(BM_MillionLights_FullEvaluation_BeamsTowardEye)->Unit(benchmark::kMillisecond);

// The default airport, CAT II (1200 ft) at night, eye 1 km before the threshold.
struct Airport {
  Scene plain = default_scene();
  Scene with_far;
  FrameConditions frame;
  Airport() {
    with_far = plain;
    std::mt19937_64 rng(777);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (std::uint32_t i = 0; i < 1000000; ++i) {
      // A ring between 20 and 60 km from the airport.
      const double r = 20000.0 + 40000.0 * u(rng), a = 2.0 * kPi * u(rng);
      LightPoint p;
      p.id = static_cast<std::uint32_t>(with_far.lights.size());
      p.definition = 0;
      p.east_m = r * std::sin(a);
      p.north_m = r * std::cos(a);
      p.axis_azimuth_deg = 360.0 * u(rng);
      with_far.lights.push_back(p);
    }
    IcaoThreshold icao;
    ConditionInputs in;
    in.rvr = feet(1200.0);
    in.background = kDefaultNightBackground;
    const Conditions c = resolve_conditions(plain, icao, in);
    frame = c.frame(eye_on_approach(plain.runway_ends[0], Metres(1000.0)));
  }
};
const Airport& airport() {
  static const Airport a;
  return a;
}

void BM_DefaultAirport_CatII(benchmark::State& state) {
  static const LightpointScheduler s(airport().plain, side_by_side_channels(1));
  FrameSchedule out;
  for (auto _ : state) {
    s.schedule_into(airport().frame, out);
    benchmark::DoNotOptimize(out.counts.visible);
  }
}
BENCHMARK(BM_DefaultAirport_CatII)->Unit(benchmark::kMicrosecond);

void BM_DefaultAirport_CatII_PlusMillionFarLights(benchmark::State& state) {
  static const LightpointScheduler s(airport().with_far, side_by_side_channels(1));
  FrameSchedule out;
  for (auto _ : state) {
    s.schedule_into(airport().frame, out);
    benchmark::DoNotOptimize(out.counts.visible);
  }
}
BENCHMARK(BM_DefaultAirport_CatII_PlusMillionFarLights)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
