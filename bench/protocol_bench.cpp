// Protocol codec speed (issue 7: encode + CRC of a 4000-point list at >= 1 GB/s), against a
// plain copy of the same bytes in the same run (the memory floor), and the CRC alone in both
// its forms.
// Run: build/release/bench/caligo_protocol_bench --benchmark_min_time=0.3
#include <benchmark/benchmark.h>

#include <cstring>
#include <vector>

#include "caligo/protocol/codec.hpp"
#include "caligo/protocol/crc32c.hpp"

namespace {

using namespace caligo::protocol;

std::vector<WirePoint> list_of(std::size_t n) {
  std::vector<WirePoint> pts(n);
  for (std::size_t i = 0; i < n; ++i) {
    pts[i] = {static_cast<std::int16_t>(i * 7), static_cast<std::int16_t>(i * 13),
              static_cast<std::uint16_t>(i * 101), i % 2 == 0};
  }
  return pts;
}

void BM_CopyList4000_Floor(benchmark::State& state) {
  const auto pts = list_of(4000);
  std::vector<std::uint8_t> out(4000 * kPointSize + 64);
  for (auto _ : state) {
    std::memcpy(out.data(), pts.data(), 4000 * kPointSize);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * 4000 * kPointSize);
}
BENCHMARK(BM_CopyList4000_Floor);

void BM_EncodeList4000(benchmark::State& state) {
  const auto pts = list_of(4000);
  ListChunk c;
  c.list_id = 1, c.chunk_count = 1, c.total_points = 4000;
  c.points = PointsView::of(pts);
  const Message m = c;
  std::vector<std::uint8_t> out(frame_size(m));
  for (auto _ : state) {
    benchmark::DoNotOptimize(encode_frame(m, 1, 0, out));
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * out.size()));
}
BENCHMARK(BM_EncodeList4000);

void BM_DecodeList4000(benchmark::State& state) {
  const auto pts = list_of(4000);
  ListChunk c;
  c.list_id = 1, c.chunk_count = 1, c.total_points = 4000;
  c.points = PointsView::of(pts);
  const std::vector<std::uint8_t> f = encode_frame(c, 1);
  for (auto _ : state) {
    const Decoded d = decode_frame(f);
    benchmark::DoNotOptimize(d.size);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * f.size()));
}
BENCHMARK(BM_DecodeList4000);

void BM_Crc32c(benchmark::State& state) {
  std::vector<std::uint8_t> data(32 * 1024, 0x5a);
  for (auto _ : state) benchmark::DoNotOptimize(crc32c(data));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * data.size()));
}
BENCHMARK(BM_Crc32c);

void BM_Crc32cPortable(benchmark::State& state) {
  std::vector<std::uint8_t> data(32 * 1024, 0x5a);
  for (auto _ : state) benchmark::DoNotOptimize(crc32c_portable(data));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * data.size()));
}
BENCHMARK(BM_Crc32cPortable);

}  // namespace

BENCHMARK_MAIN();
