// CIGI 3.3: decoding a 1 KB host datagram (IG Control, the ownship and 14 other entities, the
// environment, components) against the floor of copying it once; target ≤ 1 µs (issue 15).
// Start of Frame latency on loopback: a host sends IG Control + Entity Control to an in-process
// `caligo ig --sync host` (default airport, one channel, calligraphic, no video) every 5 ms and
// times the round trip to the Start of Frame; the floor is the same round trip through a plain
// UDP echo on the same sockets. Target: Start of Frame ≤ 1 ms after the IG Control arrives, at
// p99 (the IG's own figure, receive to send, is the counter ig_sof_p99_us).
// Run: build/release/bench/caligo_cigi_bench --benchmark_repetitions=3
//      --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>
#include <vector>

#include "caligo/calligraphic/projector.hpp"
#include "caligo/host/image_generator.hpp"
#include "caligo/protocol/cigi.hpp"
#include "caligo/protocol/udp.hpp"
#include "caligo/raster/display.hpp"

namespace {

using namespace caligo;
namespace cigi = protocol::cigi;
using Clock = std::chrono::steady_clock;

std::vector<std::uint8_t> kilobyte_datagram() {
  std::vector<cigi::Packet> p;
  cigi::IgControl ig;
  ig.host_frame = 1234;
  p.push_back(ig);
  for (std::uint16_t e = 0; e < 15; ++e) {
    cigi::EntityControl ec;
    ec.entity_id = e;
    ec.lat_deg = 47.45 + 0.001 * e;
    ec.lon_deg = 8.56;
    ec.alt_m = 700.0;
    ec.yaw_deg = 280.0f;
    p.push_back(ec);
  }
  cigi::ViewControl v;
  p.push_back(v);
  p.push_back(cigi::CelestialSphereControl{});
  cigi::AtmosphereControl a;
  a.visibility_m = 365.76f;
  p.push_back(a);
  cigi::WeatherControl w;
  w.weather_enable = true;
  w.visibility_m = 300.0f;
  p.push_back(w);
  for (int k = 0; k < 4; ++k) p.push_back(cigi::ShortComponentControl{});
  const std::vector<std::uint8_t> d = cigi::encode(p, cigi::ByteOrder::big);
  return d;
}

void BM_DecodeDatagram1KB(benchmark::State& state) {
  const std::vector<std::uint8_t> d = kilobyte_datagram();
  cigi::DecodedMessage m;
  for (auto _ : state) {
    const cigi::DecodeResult r = cigi::decode(d, m);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(m.packets.data());
  }
  state.counters["bytes"] = static_cast<double>(d.size());
  state.counters["packets"] = static_cast<double>(m.packets.size());
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * d.size()));
}
BENCHMARK(BM_DecodeDatagram1KB);

// Floor: the datagram copied once (what taking it from the socket costs at the least).
void BM_CopyDatagram1KBFloor(benchmark::State& state) {
  const std::vector<std::uint8_t> d = kilobyte_datagram();
  std::vector<std::uint8_t> copy(d.size());
  for (auto _ : state) {
    std::memcpy(copy.data(), d.data(), d.size());
    benchmark::DoNotOptimize(copy.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * d.size()));
}
BENCHMARK(BM_CopyDatagram1KBFloor);

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

std::vector<std::uint8_t> host_frame(std::uint32_t k) {
  std::vector<std::uint8_t> d;
  cigi::IgControl ig;
  ig.host_frame = k;
  cigi::append(d, ig, cigi::ByteOrder::big);
  cigi::EntityControl e;
  // 1 km out on the default airport's 28 approach, 3 degrees.
  e.lat_deg = 47.44641;
  e.lon_deg = 8.59256;
  e.alt_m = 430.0 + 68.4;
  e.yaw_deg = 280.0f;
  e.pitch_deg = -3.0f;
  cigi::append(d, e, cigi::ByteOrder::big);
  return d;
}

// Round trips, one every 5 ms, to `to`; the time of each as the iteration's.
void round_trips(benchmark::State& state, protocol::UdpSocket& client,
                 const protocol::UdpEndpoint& to, std::vector<double>& rtt) {
  std::vector<std::uint8_t> buf(2048);
  std::uint32_t k = 0;
  for (auto _ : state) {
    const std::vector<std::uint8_t> d = host_frame(++k);
    const auto t0 = Clock::now();
    client.send_to(to, d);
    const auto r = client.receive(buf, std::chrono::milliseconds(200));
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!r) {
      state.SkipWithError("no answer within 200 ms");
      break;
    }
    state.SetIterationTime(s);
    rtt.push_back(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!rtt.empty()) {
    state.counters["rtt_p50_us"] = quantile(rtt, 0.5) * 1e6;
    state.counters["rtt_p99_us"] = quantile(rtt, 0.99) * 1e6;
  }
}

void BM_StartOfFrameRoundTrip(benchmark::State& state) {
  IcaoThreshold icao;
  const Scene scene = default_scene();
  const raster::DisplayProfile display = raster::default_display();
  const host::HybridHost hybrid(scene, raster::display_channels(display, 1), display,
                                calligraphic::default_projector(), icao);
  ConditionInputs in;
  host::IgSession session(scene, icao, in);
  host::IgLoopOptions options;
  options.listen.port = 0;
  options.host_port = 0;
  std::atomic<std::uint16_t> port{0};
  options.on_listening = [&](const protocol::UdpEndpoint& at) { port = at.port; };
  std::atomic<bool> stop{false};
  host::IgSummary summary;
  std::thread ig(
      [&] { summary = host::run_image_generator(hybrid, nullptr, session, {}, options, stop); });
  while (port == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  protocol::UdpSocket client(0x7f000001, 0);
  std::vector<double> rtt;
  round_trips(state, client, {0x7f000001, port}, rtt);
  stop = true;
  ig.join();
  state.counters["ig_sof_p50_us"] = summary.sof_latency_p50_s * 1e6;
  state.counters["ig_sof_p99_us"] = summary.sof_latency_p99_s * 1e6;
  state.counters["frames_drawn"] = static_cast<double>(summary.ig_frames);
}
BENCHMARK(BM_StartOfFrameRoundTrip)
    ->UseManualTime()
    ->Iterations(1000)
    ->Unit(benchmark::kMicrosecond);

// Floor: the same round trip through a UDP echo that answers at once.
void BM_UdpEchoRoundTripFloor(benchmark::State& state) {
  protocol::UdpSocket echo(0x7f000001, 0);
  std::atomic<bool> stop{false};
  std::thread t([&] {
    std::vector<std::uint8_t> buf(2048);
    while (!stop) {
      const auto r = echo.receive(buf, std::chrono::milliseconds(20));
      if (r) echo.send_to(r->from, std::span<const std::uint8_t>(buf.data(), 24));
    }
  });
  protocol::UdpSocket client(0x7f000001, 0);
  std::vector<double> rtt;
  round_trips(state, client, echo.local(), rtt);
  stop = true;
  t.join();
}
BENCHMARK(BM_UdpEchoRoundTripFloor)
    ->UseManualTime()
    ->Iterations(1000)
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
