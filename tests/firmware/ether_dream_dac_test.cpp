// The emulated Ether Dream DAC: its playback state machine, buffer and point clock as the
// protocol describes them (docs/ether-dream.md), driven through the codec's bytes.
#include "caligo/firmware/ether_dream_dac.hpp"

#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

namespace caligo::firmware {
namespace {

namespace ed = protocol::ether_dream;
using Bytes = std::vector<std::uint8_t>;

std::vector<ed::DacResponse> replies_of(const Bytes& bytes) {
  std::vector<ed::DacResponse> out;
  for (std::size_t at = 0; at + ed::kResponseBytes <= bytes.size(); at += ed::kResponseBytes) {
    out.push_back(ed::decode_response(std::span(bytes).subspan(at, ed::kResponseBytes)));
  }
  return out;
}

std::vector<ed::Point> ramp(int n, int from = 0) {
  std::vector<ed::Point> p(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    p[static_cast<std::size_t>(k)].x = static_cast<std::int16_t>(from + k);
  return p;
}

TEST(EtherDreamDac, PlaysWhatItWasSentAtTheRateAndThenUnderruns) {
  EtherDreamDac dac;
  Bytes in, out;
  dac.greet(out);
  ed::encode_prepare(in);
  ed::encode_data(in, ramp(100));
  ed::encode_begin(in, 0, 30000);
  EXPECT_EQ(dac.receive(in, out), 3U);
  const auto r = replies_of(out);
  ASSERT_EQ(r.size(), 4U);
  EXPECT_EQ(r[0].command, '?');
  for (int k = 1; k < 4; ++k) EXPECT_EQ(r[static_cast<std::size_t>(k)].response, ed::Response::ack);
  EXPECT_EQ(r[2].status.buffer_fullness, 100);
  EXPECT_EQ(r[3].status.playback, ed::PlaybackState::playing);
  std::vector<ed::Point> played;
  dac.play(100.0 / 30000.0, [&](const ed::Point& p) { played.push_back(p); });
  EXPECT_EQ(played, ramp(100));
  EXPECT_EQ(dac.status().point_count, 100U);
  EXPECT_EQ(dac.counters().underruns, 0U);
  dac.play(1.0 / 30000.0, [&](const ed::Point& p) { played.push_back(p); });
  EXPECT_EQ(played.size(), 100U);
  EXPECT_EQ(dac.counters().underruns, 1U);
  EXPECT_EQ(dac.status().playback, ed::PlaybackState::idle);
  EXPECT_NE(dac.status().playback_flags & 2U, 0U);  // underflow
}

TEST(EtherDreamDac, NaksWhatItCannotDo) {
  EtherDreamDacConfig config;
  config.buffer_capacity = 50;
  EtherDreamDac dac(config);
  Bytes in, out;
  ed::encode_data(in, ramp(1));         // idle: invalid
  ed::encode_begin(in, 0, 30000);       // not prepared: invalid
  ed::encode_prepare(in);               // ack
  ed::encode_begin(in, 0, 200000);      // above the maximum rate: invalid
  ed::encode_data(in, ramp(51));        // more than the buffer holds: full
  ed::encode_data(in, ramp(50));        // ack
  ed::encode_emergency_stop(in);        // ack
  ed::encode_data(in, ramp(1));         // stop condition
  ed::encode_clear_emergency_stop(in);  // ack
  ed::encode_prepare(in);               // ack
  in.push_back('z');                    // not a command: invalid
  dac.receive(in, out);
  const auto r = replies_of(out);
  const std::vector<ed::Response> want = {
      ed::Response::nak_invalid, ed::Response::nak_invalid, ed::Response::ack,
      ed::Response::nak_invalid, ed::Response::nak_full,    ed::Response::ack,
      ed::Response::ack,         ed::Response::nak_stop,    ed::Response::ack,
      ed::Response::ack,         ed::Response::nak_invalid};
  ASSERT_EQ(r.size(), want.size());
  for (std::size_t k = 0; k < want.size(); ++k) EXPECT_EQ(r[k].response, want[k]) << k;
  EXPECT_EQ(r.back().command, 'z');
  EXPECT_EQ(dac.counters().naks, 6U);
  EXPECT_EQ(dac.counters().overflows, 1U);
  EXPECT_EQ(dac.counters().emergency_stops, 1U);
  EXPECT_EQ(dac.counters().invalid_bytes, 1U);
  EXPECT_EQ(dac.counters().points_received, 50U);
  EXPECT_EQ(r[6].status.light_engine, ed::LightEngineState::emergency_stop);
}

TEST(EtherDreamDac, CommandsSplitAcrossReadsAreTheSame) {
  Bytes in;
  ed::encode_prepare(in);
  ed::encode_data(in, ramp(40, 7));
  ed::encode_begin(in, 0, 20000);
  ed::encode_queue_rate(in, 10000);
  EtherDreamDac whole, bytewise;
  Bytes a, b;
  whole.receive(in, a);
  for (const std::uint8_t byte : in) bytewise.receive(std::span(&byte, 1), b);
  EXPECT_EQ(a, b);
  std::vector<ed::Point> pa, pb;
  whole.play(1.0, [&](const ed::Point& p) { pa.push_back(p); });
  bytewise.play(1.0, [&](const ed::Point& p) { pb.push_back(p); });
  EXPECT_EQ(pa, ramp(40, 7));
  EXPECT_EQ(pa, pb);
}

TEST(EtherDreamDac, AQueuedRateTakesOverAtTheMarkedPoint) {
  EtherDreamDac dac;
  Bytes in, out;
  std::vector<ed::Point> points = ramp(200);
  points[50].control = ed::kRateChangeBit;
  ed::encode_prepare(in);
  ed::encode_data(in, points);
  ed::encode_begin(in, 0, 30000);
  ed::encode_queue_rate(in, 10000);
  dac.receive(in, out);
  // 50 points at 30 kpps (1/600 s), then the marked one and on at 10 kpps: 0.01 s more, 100.
  std::size_t n = 0;
  dac.play(50.0 / 30000.0 + 100.0 / 10000.0 + 1e-9, [&](const ed::Point&) { ++n; });
  EXPECT_EQ(n, 150U);
  EXPECT_EQ(dac.status().point_rate, 10000U);
}

}  // namespace
}  // namespace caligo::firmware
