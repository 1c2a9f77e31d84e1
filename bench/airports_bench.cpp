// Real airports from apt.dat (issue 21), on a synthetic world file of 100 MB written once per run
// (34 000 airports, ~3 kB each as real ones average: two lit runways, lighting objects, a beacon,
// lit taxiway lines with Bezier nodes and a pavement; a cluster of 60 around one point).
//
// - FindOneAirport: the last airport of the file found by --scene PATH:ICAO (target ≥ 200 MB/s),
//   against its floor in the same run: reading the same bytes and finding each line's end
//   (memchr), the least any line reader does. Plain and gzip.
// - AirportsWithin100km: every airport within 100 km of the cluster's point read and laid out
//   as one scene (--scene PATH:* --within 100km --of ...): the whole wait, with lights per second
//   generated.
// Run: build/release/bench/caligo_airports_bench --benchmark_min_time=1 --benchmark_repetitions=5
//      --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "caligo/airports/airport_scene.hpp"
#include "caligo/airports/apt_dat.hpp"

namespace {

using namespace caligo;
using namespace caligo::airports;

constexpr double kClusterLat = 47.3, kClusterLon = 8.5;
constexpr std::size_t kTargetBytes = 100u << 20;

void append(std::string& s, const char* fmt, auto... args) {
  char buf[512];
  const int n = std::snprintf(buf, sizeof buf, fmt, args...);
  s.append(buf, static_cast<std::size_t>(n));
}

// One airport about (lat, lon): two crossing lit runways and the rest.
void airport(std::string& s, int index, double lat, double lon) {
  const double m_lat = 1.0 / 111132.0,
               m_lon = 1.0 / (111320.0 * std::cos(lat * 3.14159265 / 180.0));
  append(s, "1 %d 0 0 Y%05d Synthetic %d\n", 100 + index % 3000, index, index);
  append(s, "1302 city Synthetic\n1302 datum_lat %.8f\n1302 datum_lon %.8f\n", lat, lon);
  const auto rw = [&](double az, double len, const char* a, const char* b, int approach) {
    const double dx = std::sin(az) * len / 2, dy = std::cos(az) * len / 2;
    append(s,
           "100 45.00 1 0 0.25 1 3 1 %s %.8f %.8f 0.00 60.00 3 %d 1 0 %s %.8f %.8f 0.00 0.00 3 8 0 "
           "2\n",
           a, lat - dy * m_lat, lon - dx * m_lon, approach, b, lat + dy * m_lat, lon + dx * m_lon);
  };
  rw(0.3, 3000.0, "02", "20", 2);
  rw(1.9, 2200.0, "11", "29", 5);
  append(s, "21 %.8f %.8f 2 17.19 3.00 02 PAPI-4L\n", lat - 0.008, lon - 0.0003);
  append(s, "21 %.8f %.8f 3 197.19 3.00 20 PAPI-4R\n", lat + 0.008, lon + 0.0003);
  append(s, "18 %.8f %.8f 1 BCN\n", lat + 0.002, lon + 0.004);
  append(s, "14 %.8f %.8f 30 0 Tower\n1300 %.8f %.8f 90.0 gate jets Stand 1\n", lat, lon, lat, lon);
  // Lit taxiway lines, straight and curved, and an unlit pavement.
  for (int k = 0; k < 4; ++k) {
    const double y = lat + (k - 2) * 300.0 * m_lat, x = lon + 400.0 * m_lon;
    append(s, "120 Taxiway %d\n111 %.8f %.8f 1 101\n112 %.8f %.8f %.8f %.8f 1 101\n", k, y, x,
           y + 500 * m_lat, x + 20 * m_lon, y + 540 * m_lat, x + 60 * m_lon);
    append(s, "111 %.8f %.8f 1 102\n115 %.8f %.8f\n", y + 700 * m_lat, x + 200 * m_lon,
           y + 700 * m_lat, x + 600 * m_lon);
  }
  append(s, "110 1 0.25 0.00 Apron\n");
  for (int k = 0; k < 8; ++k) {
    append(s, "%d %.8f %.8f 1\n", k == 7 ? 113 : 111, lat + 0.001 * std::cos(k),
           lon + 0.001 * std::sin(k));
  }
  for (int k = 0; k < 6; ++k) append(s, "1201 %.8f %.8f both %d A%d\n", lat + k * 1e-4, lon, k, k);
  append(s, "1050 121900 Ground\n1051 118100 Tower\n\n");
}

struct World {
  std::string plain = (std::filesystem::temp_directory_path() / "caligo_bench_world.dat").string();
  std::string gz = plain + ".gz";
  std::string last_icao;
  std::size_t bytes = 0;
  World() {
    std::string s = "I\n1200 Version - caligo synthetic world for benchmarks\n\n";
    std::mt19937_64 rng(2112);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int index = 0;
    // The cluster: 60 airports within 90 km of the point.
    for (; index < 60; ++index) {
      airport(s, index, kClusterLat + 0.55 * u(rng), kClusterLon + 0.8 * u(rng));
    }
    while (s.size() < kTargetBytes) {
      const double lat = 60.0 * u(rng), lon = 179.0 * u(rng);
      if (std::fabs(lat - kClusterLat) < 3 && std::fabs(lon - kClusterLon) < 4) continue;
      airport(s, index++, lat, lon);
    }
    char icao[16];
    std::snprintf(icao, sizeof icao, "Y%05d", index - 1);
    last_icao = icao;
    s += "99\n";
    bytes = s.size();
    std::FILE* f = std::fopen(plain.c_str(), "wb");
    std::fwrite(s.data(), 1, s.size(), f);
    std::fclose(f);
    gzFile g = gzopen(gz.c_str(), "wb6");
    gzwrite(g, s.data(), static_cast<unsigned>(s.size()));
    gzclose(g);
  }
  ~World() {
    std::filesystem::remove(plain);
    std::filesystem::remove(gz);
  }
};

World& world() {
  static World w;
  return w;
}

void BM_FindOneAirport(benchmark::State& state) {
  const bool compressed = state.range(0) != 0;
  World& w = world();
  const std::string& path = compressed ? w.gz : w.plain;
  std::size_t runways = 0;
  for (auto _ : state) {
    const AptAirport a = find_airport(path, w.last_icao);
    runways += a.runways.size();
  }
  benchmark::DoNotOptimize(runways);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * w.bytes));
  state.SetLabel(compressed ? "gzip" : "plain");
}
BENCHMARK(BM_FindOneAirport)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The floor: the same bytes read through the same zlib calls, every line's end found.
void BM_LineScanFloor(benchmark::State& state) {
  const bool compressed = state.range(0) != 0;
  World& w = world();
  const std::string& path = compressed ? w.gz : w.plain;
  std::vector<char> buffer(1u << 20);
  std::size_t lines = 0;
  for (auto _ : state) {
    gzFile g = gzopen(path.c_str(), "rb");
    gzbuffer(g, 256 * 1024);
    int n = 0;
    while ((n = gzread(g, buffer.data(), static_cast<unsigned>(buffer.size()))) > 0) {
      const char* p = buffer.data();
      const char* end = p + n;
      while (
          (p = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p))))) {
        ++lines, ++p;
      }
    }
    gzclose(g);
  }
  benchmark::DoNotOptimize(lines);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * w.bytes));
  state.SetLabel(compressed ? "gzip" : "plain");
}
BENCHMARK(BM_LineScanFloor)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_AirportsWithin100km(benchmark::State& state) {
  World& w = world();
  AptSceneName name;
  name.path = w.plain;
  name.icao = "*";
  std::size_t lights = 0, airports = 0;
  for (auto _ : state) {
    const Scene s = load_apt_scene(name, LatLon{kClusterLat, kClusterLon}, 100e3);
    lights += s.lights.size();
    airports += s.runway_ends.size() / 4;
  }
  state.counters["lights_per_s"] =
      benchmark::Counter(static_cast<double>(lights), benchmark::Counter::kIsRate);
  state.counters["airports"] =
      static_cast<double>(airports) / static_cast<double>(state.iterations());
  state.counters["lights"] = static_cast<double>(lights) / static_cast<double>(state.iterations());
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * w.bytes));
}
BENCHMARK(BM_AirportsWithin100km)->Unit(benchmark::kMillisecond);

// Laying out the cluster's airports alone (the scene generator, no file): lights per second.
void BM_LayOutCluster(benchmark::State& state) {
  World& w = world();
  const std::vector<AptAirport> found =
      airports_within(w.plain, LatLon{kClusterLat, kClusterLon}, 100e3);
  std::size_t lights = 0;
  for (auto _ : state) {
    const Scene s = airports_scene(found, LatLon{kClusterLat, kClusterLon});
    lights += s.lights.size();
  }
  state.counters["lights_per_s"] =
      benchmark::Counter(static_cast<double>(lights), benchmark::Counter::kIsRate);
  state.counters["lights"] = static_cast<double>(lights) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_LayOutCluster)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
