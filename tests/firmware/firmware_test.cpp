#include "caligo/firmware/projector_firmware.hpp"

#include "caligo/firmware/field_clock.hpp"

#include <atomic>
#include <cstdlib>
#include <map>
#include <new>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "caligo/protocol/transport.hpp"

// Counts heap allocations while `g_counting` is set: the proof that the firmware allocates
// nothing after start-up.
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace
void* operator new(std::size_t n) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace caligo::firmware {
namespace {

using namespace caligo::protocol;

constexpr std::uint64_t kMs = 1000000;

// The host side of a session, as a test drives it.
struct Host {
  std::uint32_t sequence = 1;
  std::vector<std::uint8_t> frames;  // what it sends, concatenated
  void send(const Message& m, bool want_ack = true) {
    const auto f = encode_frame(m, sequence++, want_ack ? kFlagAckRequested : 0);
    frames.insert(frames.end(), f.begin(), f.end());
  }
  void send_list(std::uint32_t id, std::span<const WirePoint> pts, int chunks, std::uint32_t field,
                 std::uint8_t version = kVersion) {
    const std::size_t per = (pts.size() + chunks - 1) / chunks;
    for (int k = 0; k < chunks; ++k) {
      const std::size_t first = std::min(pts.size(), k * per);
      const std::size_t n = std::min(per, pts.size() - first);
      ListChunk c;
      c.list_id = id, c.chunk_index = static_cast<std::uint16_t>(k);
      c.chunk_count = static_cast<std::uint16_t>(chunks);
      c.total_points = static_cast<std::uint32_t>(pts.size());
      c.first_point = static_cast<std::uint32_t>(first);
      c.points = PointsView::of(pts.subspan(first, n), version);
      send(c);
    }
    send(Commit{id, static_cast<std::uint32_t>(pts.size()), points_crc(pts, version), field});
  }
};

std::vector<Decoded> replies_of(ProjectorFirmware& fw, std::vector<std::uint8_t>& keep) {
  keep.assign(fw.replies().begin(), fw.replies().end());
  fw.clear_replies();
  std::vector<Decoded> out;
  std::span<const std::uint8_t> rest(keep);
  while (!rest.empty()) {
    const Decoded d = decode_frame(rest);
    EXPECT_EQ(d.status, DecodeStatus::frame);
    if (d.status != DecodeStatus::frame) break;
    out.push_back(d);
    rest = rest.subspan(d.size);
  }
  return out;
}

std::vector<WirePoint> list_points(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> c(-32767, 32767);
  std::vector<WirePoint> p(n);
  for (WirePoint& q : p) {
    q = {static_cast<std::int16_t>(c(rng)), static_cast<std::int16_t>(c(rng)),
         static_cast<std::uint16_t>(c(rng) + 32767), c(rng) % 7 == 0};
  }
  return p;
}

TEST(Firmware, SessionCommitAndSwapAtTheField) {
  ProjectorFirmware fw;
  FrameReader reader;
  Host host;
  host.send(Hello{1, 1}, false);
  const auto pts = list_points(1000, 1);
  host.send_list(7, pts, 3, 2);  // current at field 2
  fw.receive(reader, host.frames, 0);
  std::vector<std::uint8_t> keep;
  const auto r = replies_of(fw, keep);
  ASSERT_EQ(r.size(), 5u);  // capabilities, three chunk ACKs, the commit ACK
  EXPECT_EQ(std::get<Capabilities>(r[0].message).max_points, 4000u);
  for (std::size_t i = 1; i < r.size(); ++i) EXPECT_EQ(type_of(r[i].message), MessageType::ack);
  EXPECT_TRUE(fw.executing().empty());
  fw.vsync(1 * kMs);  // field 1: not yet
  EXPECT_TRUE(fw.executing().empty());
  EXPECT_EQ(fw.status().pending_list, 7u);
  fw.vsync(2 * kMs);  // field 2: swapped in
  ASSERT_EQ(fw.executing().size(), pts.size());
  EXPECT_TRUE(std::equal(pts.begin(), pts.end(), fw.executing().begin()));
  EXPECT_EQ(fw.status().current_list, 7u);
  EXPECT_EQ(fw.status().fields_drawn, 1u);
}

// Version negotiation (SPEC.md "Sessions"): the newest version both speak; firmware from before
// colour answers 1 and refuses colour records as an unsupported version, keeping its list.
TEST(Firmware, NegotiatesTheNewestCommonVersionAndAVersionOnePeerRefusesColour) {
  const auto caps_for = [](std::uint8_t fw_max, Hello hello) {
    FirmwareConfig config;
    config.max_version = fw_max;
    ProjectorFirmware fw(config);
    FrameReader reader;
    Host host;
    host.send(hello, false);
    fw.receive(reader, host.frames, 0);
    std::vector<std::uint8_t> keep;
    const auto r = replies_of(fw, keep);
    EXPECT_EQ(r.size(), 1u);
    return r.empty() ? 0 : std::get<Capabilities>(r[0].message).version;
  };
  EXPECT_EQ(caps_for(2, Hello{1, 2}), 2);
  EXPECT_EQ(caps_for(1, Hello{1, 2}), 1);
  EXPECT_EQ(caps_for(2, Hello{1, 1}), 1);
  EXPECT_EQ(caps_for(1, Hello{2, 2}), 0);  // none in common
  EXPECT_EQ(caps_for(2, Hello{2, 7}), 2);

  std::vector<WirePoint> pts = list_points(50, 9);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    pts[i].gun = {static_cast<std::uint16_t>(i * 1000), 65535, static_cast<std::uint16_t>(i)};
  }
  for (const std::uint8_t fw_max : {std::uint8_t{1}, std::uint8_t{2}}) {
    FirmwareConfig config;
    config.max_version = fw_max;
    ProjectorFirmware fw(config);
    FrameReader reader;
    Host host;
    host.send_list(1, pts, 1, 1, kVersion);  // white records: both take them
    fw.receive(reader, host.frames, 0);
    fw.vsync(1 * kMs);
    ASSERT_EQ(fw.executing_list_id(), 1u) << int(fw_max);
    for (const WirePoint& q : fw.executing()) {
      EXPECT_EQ(q.gun, (std::array<std::uint16_t, 3>{kFullGun, kFullGun, kFullGun}));
    }
    std::vector<std::uint8_t> keep;
    (void)replies_of(fw, keep);
    Host colour;
    colour.sequence = 100;
    colour.send_list(2, pts, 2, 2, kColourVersion);
    fw.receive(reader, colour.frames, 2 * kMs);
    fw.vsync(2 * kMs);
    const auto r = replies_of(fw, keep);
    ASSERT_EQ(r.size(), 3u);
    if (fw_max == 1) {
      // Both chunks refused for their version, then the commit of a list it never assembled.
      EXPECT_EQ(std::get<Nak>(r[0].message).reason, NakReason::unsupported_version);
      EXPECT_EQ(std::get<Nak>(r[0].message).detail, 2);
      EXPECT_EQ(std::get<Nak>(r[2].message).reason, NakReason::incomplete_list);
      EXPECT_EQ(fw.executing_list_id(), 1u);  // still the white list
    } else {
      for (const Decoded& d : r) EXPECT_EQ(type_of(d.message), MessageType::ack);
      ASSERT_EQ(fw.executing_list_id(), 2u);
      EXPECT_TRUE(std::equal(pts.begin(), pts.end(), fw.executing().begin()));
    }
  }
}

// A projector with colour runs a point of code energy E with guns g as the dwell for E / s,
// s = Σ w_c g_c / 65535, so the guns together deliver E; without colour the guns are ignored.
TEST(BeamSequencer, ColourSharesTheBeamAndKeepsTheLuminanceEnergy) {
  BeamModel model;
  model.colour = true;
  model.gun_luminance = {0.2126, 0.7152, 0.0722};
  BeamSequencer seq(model, 16);
  const IntensityEncoding enc(model.lsb());
  std::vector<WirePoint> pts(4);
  const std::uint16_t code = enc.encode(model.lsb() * 300.0);
  pts[0] = {100, 100, code, false, {kFullGun, kFullGun, kFullGun}};
  pts[1] = {200, 100, code, false, {kFullGun, 0, 0}};  // red alone: s = 0.2126
  pts[2] = {300, 100, code, false, {0, 0, kFullGun}};  // blue alone: s = 0.0722
  pts[3] = {400, 100, code, false, {kFullGun, 32768, 0}};
  const auto cmds = seq.sequence(pts, 2500000);
  ASSERT_EQ(cmds.size(), 5u);  // and the park
  const double e = enc.energy(code);
  const double share[] = {1.0, 0.2126, 0.0722, 0.2126 + 0.7152 * 32768.0 / 65535.0};
  for (int i = 0; i < 4; ++i) {
    const BeamCommand& c = cmds[static_cast<std::size_t>(i)];
    EXPECT_EQ(c.gun, pts[static_cast<std::size_t>(i)].gun);
    EXPECT_NEAR(c.energy_lx / e, 1.0, 0.0025) << i;  // the realisation's 0.25 %
    const double beam = model.illuminance_lx_per_current_second *
                        model.current_levels[c.current_level] * c.dwell_ns * 1e-9;
    EXPECT_NEAR(beam * share[i] / e, 1.0, 0.003) << i;  // the beam ran E / s
  }
  EXPECT_GT(cmds[2].dwell_ns * model.current_levels[cmds[2].current_level],
            10.0 * cmds[0].dwell_ns * model.current_levels[cmds[0].current_level]);
  model.colour = false;  // a monochrome projector: every point white at its code's energy
  BeamSequencer mono(model, 16);
  const auto white = mono.sequence(pts, 2500000);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(white[static_cast<std::size_t>(i)].dwell_ns, cmds[0].dwell_ns);
    EXPECT_EQ(white[static_cast<std::size_t>(i)].gun,
              (std::array<std::uint16_t, 3>{kFullGun, kFullGun, kFullGun}));
  }
}

// Frames the reader rejects are NAKed one by one, each with its own reason, in their place
// between the frames around them — also when they come together in one reception (a receiver
// that NAKs once a batch, with the last reason, would give ACK, NAK bad_magic, ACK).
TEST(Firmware, EachRejectedFrameIsNakedInItsPlace) {
  ProjectorFirmware fw;
  FrameReader reader;
  std::vector<std::uint8_t> stream = encode_frame(Heartbeat{1}, 1, kFlagAckRequested);
  std::vector<std::uint8_t> bad_crc = encode_frame(Heartbeat{2}, 2, kFlagAckRequested);
  bad_crc[kHeaderSize] ^= 0xff;  // a payload byte: the frame's CRC fails
  std::vector<std::uint8_t> bad_version = encode_frame(Heartbeat{3}, 3, kFlagAckRequested);
  bad_version[4] = 99;  // its header refused; the rest of it is not a frame (no magic)
  const std::vector<std::uint8_t> good = encode_frame(Heartbeat{4}, 4, kFlagAckRequested);
  for (const std::vector<std::uint8_t>& f : {bad_crc, bad_version, good}) {
    stream.insert(stream.end(), f.begin(), f.end());
  }
  fw.receive(reader, stream, 1 * kMs);
  std::vector<std::uint8_t> keep;
  const std::vector<Decoded> r = replies_of(fw, keep);
  ASSERT_EQ(r.size(), 5u);
  EXPECT_EQ(std::get<Ack>(r[0].message).sequence, 1u);
  EXPECT_EQ(std::get<Nak>(r[1].message), (Nak{2, NakReason::bad_crc, 0}));
  EXPECT_EQ(std::get<Nak>(r[2].message), (Nak{3, NakReason::unsupported_version, 99}));
  EXPECT_EQ(std::get<Nak>(r[3].message).reason, NakReason::bad_magic);
  EXPECT_EQ(std::get<Ack>(r[4].message).sequence, 4u);
  EXPECT_EQ(fw.status().frames_rejected, 3u);
  EXPECT_EQ(reader.rejected(), 3u);
}

TEST(Firmware, BadListsAreRefusedAndThePreviousListHeld) {
  ProjectorFirmware fw;
  FrameReader reader;
  Host host;
  const auto a = list_points(100, 2), b = list_points(100, 3);
  host.send_list(1, a, 2, 1);
  fw.receive(reader, host.frames, 0);
  fw.vsync(1 * kMs);
  ASSERT_EQ(fw.executing_list_id(), 1u);
  std::vector<std::uint8_t> keep;
  (void)replies_of(fw, keep);
  // List 2 with its second chunk missing: the commit is refused, list 1 stays.
  host.frames.clear();
  ListChunk c;
  c.list_id = 2, c.chunk_count = 2, c.total_points = 100;
  c.points = PointsView::of(std::span(b).first(50));
  host.send(c);
  host.send(Commit{2, 100, points_crc(b), 2});
  fw.receive(reader, host.frames, 2 * kMs);
  auto r = replies_of(fw, keep);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(std::get<Nak>(r[1].message).reason, NakReason::incomplete_list);
  EXPECT_EQ(std::get<Nak>(r[1].message).detail, 1);
  fw.vsync(3 * kMs);
  EXPECT_EQ(fw.executing_list_id(), 1u);
  EXPECT_EQ(fw.status().lists_lost, 1u);
  // The rest arrives, but the commit's CRC is wrong: refused again.
  host.frames.clear();
  c.chunk_index = 1, c.first_point = 50;
  c.points = PointsView::of(std::span(b).subspan(50));
  host.send(c);
  host.send(Commit{2, 100, points_crc(b) ^ 1, 4});
  // A chunk that overlaps another: a conflict.
  ListChunk overlap = c;
  overlap.chunk_index = 0, overlap.first_point = 40;
  overlap.points = PointsView::of(std::span(a).subspan(40, 20));
  host.send(overlap);
  fw.receive(reader, host.frames, 4 * kMs);
  r = replies_of(fw, keep);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(std::get<Nak>(r[1].message).reason, NakReason::list_crc_mismatch);
  EXPECT_EQ(std::get<Nak>(r[2].message).reason, NakReason::chunk_conflict);
  fw.vsync(5 * kMs);
  EXPECT_EQ(fw.executing_list_id(), 1u);
  // A corrupted frame: NAKed with bad CRC, counted.
  auto bad = encode_frame(Heartbeat{1}, 99, kFlagAckRequested);
  bad[18] ^= 0xff;
  fw.receive(reader, bad, 6 * kMs);
  r = replies_of(fw, keep);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(std::get<Nak>(r[0].message).reason, NakReason::bad_crc);
  EXPECT_GE(fw.status().frames_rejected, 4u);
  // Parameters: set, read back, refused out of range or unknown.
  host.frames.clear();
  host.send(ParamSet{Parameter::intensity_step, 3});
  host.send(ParamSet{Parameter::intensity_step, 9});
  host.send(ParamGet{static_cast<Parameter>(77)});
  fw.receive(reader, host.frames, 7 * kMs);
  r = replies_of(fw, keep);
  EXPECT_EQ(fw.intensity_step(), 3);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_EQ(std::get<ParamValue>(r[1].message).value, 3);
  EXPECT_EQ(std::get<Nak>(r[2].message).reason, NakReason::bad_field);
  EXPECT_EQ(std::get<Nak>(r[3].message).reason, NakReason::unknown_parameter);
}

// The watchdog: heartbeats every 20 ms keep the beam on; when they stop it blanks within
// 100 ms, and the next valid commit brings it back.
TEST(Firmware, WatchdogBlanksWithin100msOfSilenceAndRecovers) {
  ProjectorFirmware fw;
  FrameReader reader;
  Host host;
  const auto pts = list_points(50, 4);
  host.send_list(1, pts, 1, 1);
  fw.receive(reader, host.frames, 0);
  fw.vsync(1 * kMs);
  std::uint64_t t = 1 * kMs, last_heard = 0;
  for (; t < 500 * kMs; t += kMs) {
    if (t % (20 * kMs) == 0) {
      host.frames.clear();
      host.send(Heartbeat{t}, false);
      fw.receive(reader, host.frames, t);
      last_heard = t;
    }
    fw.tick(t);
    ASSERT_FALSE(fw.blanked()) << t;
  }
  for (; !fw.blanked(); t += kMs) {
    fw.tick(t);
    ASSERT_LE(t, last_heard + 100 * kMs + kMs) << "not blanked in time";
  }
  EXPECT_LE(t - kMs - last_heard, 100 * kMs);
  // A tick whose time is earlier than the last frame's (a frame handled on another thread, its
  // time read later) is not silence: before this tick's fix it wrapped to 2^64 ns and blanked.
  EXPECT_TRUE(fw.executing().empty());
  EXPECT_EQ(fw.status().faults & 0x8u, 0x8u);
  EXPECT_EQ(fw.status().watchdog_blanks, 1u);
  host.frames.clear();
  host.send_list(2, pts, 1, fw.field() + 1);
  fw.receive(reader, host.frames, t);
  fw.vsync(t + kMs);
  EXPECT_FALSE(fw.blanked());
  EXPECT_EQ(fw.executing_list_id(), 2u);
}

// The beam sequencer never writes past its buffer: a list longer than it is refused whole, with
// its reason; a list that fits runs.
TEST(BeamSequencer, RefusesAListLongerThanItsBuffer) {
  BeamSequencer seq(BeamModel{}, 4);
  const std::vector<WirePoint> five(5, WirePoint{100, 100, 0, false});
  EXPECT_TRUE(seq.sequence(five, 2500000).empty());
  EXPECT_EQ(seq.refusal(), SequenceRefusal::list_longer_than_buffer);
  EXPECT_STREQ(to_string(seq.refusal()), "list longer than the sequencer's buffer");
  EXPECT_EQ(seq.not_run(), 5u);
  EXPECT_EQ(seq.used_ns(), 0u);
  const std::span<const WirePoint> four(five.data(), 4);
  EXPECT_EQ(seq.sequence(four, 2500000).size(), 5u);  // four points and the return to park
  EXPECT_EQ(seq.refusal(), SequenceRefusal::none);
  EXPECT_FALSE(seq.overrun());
}

// STATUS carries the last field's beam time, by the projector's own model: here one lit point at
// the right edge (x = 1), code 0, from the default BeamModel's table: slew 0 -> 1 by linear
// interpolation between 0.5 (10 us) and 2.0 (22 us) = 14 us, settle 1.5 us, the shortest dwell
// (20 quanta of 10 ns = 0.2 us at the lowest current is code 0's energy), and 14 us back to park:
// 29.7 us. A list over the budget is cut and counted.
TEST(Firmware, StatusReportsTheLastFieldsBeamTimeAndCutFields) {
  ProjectorFirmware fw;
  FrameReader reader;
  Host host;
  const std::vector<WirePoint> edge{{32767, 0, 0, false}};
  host.send_list(1, edge, 1, 1);
  fw.receive(reader, host.frames, 0);
  EXPECT_EQ(fw.status().last_beam_time_ns, 0u);  // nothing drawn yet
  fw.vsync(1 * kMs);
  EXPECT_EQ(fw.status().last_beam_time_ns, 29700u);
  EXPECT_EQ(fw.beam().size(), 2u);
  EXPECT_EQ(fw.status().fields_cut, 0u);
  // 200 corner-to-corner points at the longest dwell: 200 x (28 + 1.5 + 20) us > 2.5 ms.
  std::vector<WirePoint> far;
  for (int i = 0; i < 200; ++i) {
    const auto c = static_cast<std::int16_t>(i % 2 ? 32767 : -32767);
    far.push_back({c, c, kMaxCode, false});
  }
  host.frames.clear();
  host.send_list(2, far, 1, fw.field() + 1);
  fw.receive(reader, host.frames, 2 * kMs);
  fw.vsync(3 * kMs);
  EXPECT_EQ(fw.executing_list_id(), 2u);
  EXPECT_EQ(fw.status().fields_cut, 1u);
  EXPECT_LE(fw.status().last_beam_time_ns, 2500000u);
  EXPECT_GT(fw.status().last_beam_time_ns, 2400000u);
}

// Mode 2 draws the documented test pattern (protocol/SPEC.md) in place of the list, which comes
// back on mode 1.
TEST(Firmware, TestPatternModeDrawsTheDocumentedGrid) {
  ProjectorFirmware fw;
  FrameReader reader;
  Host host;
  const auto pts = list_points(30, 9);
  host.send_list(1, pts, 1, 1);
  host.send(ParamSet{Parameter::mode, 2});
  fw.receive(reader, host.frames, 0);
  fw.vsync(1 * kMs);
  const auto pattern = fw.executing();
  ASSERT_EQ(pattern.size(), 25u);
  const IntensityEncoding enc(1.0);
  std::set<std::pair<int, int>> cells;
  for (std::size_t k = 0; k < pattern.size(); ++k) {
    const WirePoint& p = pattern[k];
    EXPECT_FALSE(p.blank);
    EXPECT_EQ((p.x + 24576) % 12288, 0) << k;
    EXPECT_EQ((p.y + 24576) % 12288, 0) << k;
    EXPECT_LE(std::abs(p.x), 24576);
    EXPECT_LE(std::abs(p.y), 24576);
    cells.insert({p.x, p.y});
    EXPECT_EQ(p.y, 24576 - 12288 * static_cast<int>(k / 5)) << "row by row from the top";
    if (k > 0) {
      EXPECT_DOUBLE_EQ(enc.energy(p.code) / enc.energy(pattern[k - 1].code), 2.0) << k;
      // Serpentine: each point one grid step from the one before.
      EXPECT_EQ(std::abs(p.x - pattern[k - 1].x) + std::abs(p.y - pattern[k - 1].y), 12288) << k;
    }
  }
  EXPECT_EQ(cells.size(), 25u);
  EXPECT_EQ(pattern[0].x, -24576);
  EXPECT_GT(fw.status().last_beam_time_ns, 0u);
  host.frames.clear();
  host.send(ParamSet{Parameter::mode, 1});
  fw.receive(reader, host.frames, 2 * kMs);
  ASSERT_EQ(fw.executing().size(), pts.size());
  EXPECT_TRUE(std::equal(pts.begin(), pts.end(), fw.executing().begin()));
}

// The daemon's clock: syncs every field period and, between them, a tick each millisecond; a
// late daemon gets every sync it missed, one a call.
TEST(FieldClock, SyncsAtThePeriodAndTicksBetween) {
  using C = FieldClock::Clock;
  const C::time_point t0{};
  FieldClock clock(std::chrono::microseconds(16667), t0);
  EXPECT_EQ(clock.take(t0 + std::chrono::microseconds(500)), FieldClock::Event::none);
  EXPECT_EQ(clock.next(), t0 + std::chrono::milliseconds(1));
  EXPECT_EQ(clock.wait(t0 + std::chrono::microseconds(500)), std::chrono::milliseconds(1));
  int ticks = 0;
  for (int ms = 1; ms <= 16; ++ms) {
    ticks += clock.take(t0 + std::chrono::milliseconds(ms)) == FieldClock::Event::tick;
  }
  EXPECT_EQ(ticks, 16);
  EXPECT_EQ(clock.take(t0 + std::chrono::microseconds(16667)), FieldClock::Event::vsync);
  // 50 ms late (66.7 ms): the syncs at 33.3, 50.0 and 66.67 ms come one after the other; the next
  // tick is a millisecond after.
  const auto late = t0 + std::chrono::microseconds(66700);
  EXPECT_EQ(clock.take(late), FieldClock::Event::vsync);
  EXPECT_EQ(clock.take(late), FieldClock::Event::vsync);
  EXPECT_EQ(clock.take(late), FieldClock::Event::vsync);
  EXPECT_EQ(clock.take(late), FieldClock::Event::none);
  EXPECT_EQ(clock.next(), late + std::chrono::milliseconds(1));
  EXPECT_EQ(clock.take(t0 + std::chrono::microseconds(83335)), FieldClock::Event::vsync);
}

TEST(Firmware, ATickBeforeTheLastFrameIsNotSilence) {
  ProjectorFirmware fw;
  FrameReader reader;
  Host host;
  host.send_list(1, list_points(10, 2), 1, 1);
  fw.receive(reader, host.frames, 50 * kMs);
  fw.vsync(50 * kMs + 1);
  fw.tick(50 * kMs - 1000);  // read before the frame came in
  EXPECT_FALSE(fw.blanked());
  fw.tick(149 * kMs);
  EXPECT_FALSE(fw.blanked());
  fw.tick(150 * kMs);
  EXPECT_TRUE(fw.blanked());
}

TEST(Firmware, NoHeapAllocationAfterStartUp) {
  ProjectorFirmware fw;
  FrameReader reader;
  std::vector<std::vector<std::uint8_t>> frames;
  for (std::uint32_t k = 1; k <= 200; ++k) {
    Host host;
    host.sequence = k * 10;
    host.send(Hello{1, 1});
    host.send_list(k, list_points(500 + k, k), 3, k);
    host.send(StatusRequest{});
    host.send(ParamSet{Parameter::mode, 1});
    auto bad = encode_frame(Heartbeat{k}, 1);
    bad[17] ^= 1;
    host.frames.insert(host.frames.end(), bad.begin(), bad.end());
    frames.push_back(host.frames);
  }
  g_allocations = 0;
  g_counting = true;
  for (std::uint32_t k = 0; k < frames.size(); ++k) {
    fw.receive(reader, frames[k], k * kMs);
    fw.vsync(k * kMs + kMs / 2);
    fw.tick(k * kMs + kMs / 2);
    fw.clear_replies();
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_EQ(fw.executing_list_id(), 200u);
}

// The fault test of issue 7: over a link that drops, corrupts, duplicates and reorders 5 % of
// frames each way, 10 000 fields. No list is ever drawn unless byte-identical to one the host
// committed; every committed list is drawn or reported lost (its commit NAKed or never
// acknowledged), and then the previous list is held.
TEST(Firmware, FaultyLinkNeverDrawsAWrongList) {
  ProjectorFirmware fw;
  FrameReader fw_reader, host_reader;
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // One direction of the faulty link: frames in, bytes out.
  const auto carry = [&](const std::vector<std::vector<std::uint8_t>>& in) {
    std::vector<std::vector<std::uint8_t>> out;
    for (const auto& f : in) {
      if (u(rng) < 0.05) continue;  // dropped
      std::vector<std::uint8_t> g = f;
      if (u(rng) < 0.05) {  // corrupted
        g[static_cast<std::size_t>(u(rng) * static_cast<double>(g.size()))] ^= 0x5a;
      }
      out.push_back(g);
      if (u(rng) < 0.05) out.push_back(g);  // duplicated
    }
    for (std::size_t i = 0; i + 1 < out.size(); ++i) {
      if (u(rng) < 0.05) std::swap(out[i], out[i + 1]);  // reordered
    }
    std::vector<std::uint8_t> bytes;
    for (const auto& f : out) bytes.insert(bytes.end(), f.begin(), f.end());
    return bytes;
  };
  std::map<std::uint32_t, std::vector<WirePoint>> committed;
  std::map<std::uint32_t, std::uint32_t> commit_sequence;  // list → its commit frame's sequence
  std::set<std::uint32_t> acked, nacked, drawn;
  std::uint32_t seq = 1;
  std::uint32_t previous_drawn = 0;
  const int kFields = 10000;
  for (int k = 1; k <= kFields; ++k) {
    const std::uint64_t now = static_cast<std::uint64_t>(k) * 16 * kMs;
    const auto id = static_cast<std::uint32_t>(k);
    const auto pts = list_points(8 + k % 40, static_cast<unsigned>(k));
    committed[id] = pts;
    std::vector<std::vector<std::uint8_t>> frames;
    const int chunks = 1 + k % 3;
    const std::size_t per = (pts.size() + chunks - 1) / chunks;
    for (int c = 0; c < chunks; ++c) {
      ListChunk ch;
      ch.list_id = id, ch.chunk_index = static_cast<std::uint16_t>(c);
      ch.chunk_count = static_cast<std::uint16_t>(chunks);
      ch.total_points = static_cast<std::uint32_t>(pts.size());
      ch.first_point = static_cast<std::uint32_t>(c * per);
      ch.points =
          PointsView::of(std::span(pts).subspan(c * per, std::min(per, pts.size() - c * per)));
      frames.push_back(encode_frame(ch, seq++, kFlagAckRequested));
    }
    commit_sequence[id] = seq;
    frames.push_back(encode_frame(
        Commit{id, static_cast<std::uint32_t>(pts.size()), points_crc(pts), fw.field() + 1}, seq++,
        kFlagAckRequested));
    frames.push_back(encode_frame(Heartbeat{now}, seq++));
    const std::vector<std::uint8_t> to_fw = carry(frames);
    fw.receive(fw_reader, to_fw, now);
    // The link is quiet until the next field: a frame still incomplete was cut or lied about its
    // length.
    while (fw_reader.drop_partial()) {
      fw.reject(fw_reader.last_rejection());
      fw.receive(fw_reader, {}, now);
    }
    // Replies back over the faulty link.
    std::vector<std::vector<std::uint8_t>> reply_frames;
    std::span<const std::uint8_t> rest = fw.replies();
    while (!rest.empty()) {
      const Decoded d = decode_frame(rest);
      reply_frames.emplace_back(rest.begin(), rest.begin() + static_cast<std::ptrdiff_t>(d.size));
      rest = rest.subspan(d.size);
    }
    fw.clear_replies();
    host_reader.feed(carry(reply_frames));
    for (int pass = 0; pass < 2; ++pass) {
      if (pass == 1 && !host_reader.drop_partial()) break;
      while (auto d = host_reader.next()) {
        if (const auto* a = std::get_if<Ack>(&d->message)) {
          for (const auto& [list, s] : commit_sequence) {
            if (s == a->sequence) acked.insert(list);
          }
        } else if (const auto* n = std::get_if<Nak>(&d->message)) {
          for (const auto& [list, s] : commit_sequence) {
            if (s == n->sequence) nacked.insert(list);
          }
        }
      }
    }
    while (host_reader.drop_partial()) {
    }
    fw.vsync(now + 8 * kMs);
    // What is drawn is byte-identical to a committed list, or (when its commit was lost) the
    // previous one.
    const std::uint32_t now_drawn = fw.executing_list_id();
    if (now_drawn != 0) {
      ASSERT_TRUE(committed.count(now_drawn)) << "field " << k;
      const auto& want = committed[now_drawn];
      ASSERT_EQ(fw.executing().size(), want.size()) << "field " << k;
      ASSERT_TRUE(std::equal(want.begin(), want.end(), fw.executing().begin())) << "field " << k;
      drawn.insert(now_drawn);
    }
    if (now_drawn != id) {
      ASSERT_EQ(now_drawn, previous_drawn) << "field " << k;
    }
    previous_drawn = now_drawn;
  }
  int lost_reported = 0, acked_not_drawn = 0;
  for (const auto& [list, pts] : committed) {
    const bool was_drawn = drawn.count(list) != 0;
    const bool reported_lost = nacked.count(list) != 0 || acked.count(list) == 0;
    EXPECT_TRUE(was_drawn || reported_lost) << "list " << list;
    if (!was_drawn) ++lost_reported;
    if (acked.count(list) && !was_drawn) ++acked_not_drawn;
  }
  EXPECT_EQ(acked_not_drawn, 0);
  // Most lists make it through: about 70 % (6959 to 7051 of 10 000 over six seeds of the link;
  // a list of 1 to 3 chunks and its commit each pass with 0.95 x 0.95), a binomial spread of
  // about 46; 65 % is 10 of those below.
  EXPECT_GT(drawn.size(), kFields * 65 / 100u);
  std::printf(
      "10000 fields over a 5 %% drop/corrupt/duplicate/reorder link: %zu drawn, %d lost "
      "(all reported), %u frames rejected by the projector\n",
      drawn.size(), lost_reported, fw.status().frames_rejected);
}

}  // namespace
}  // namespace caligo::firmware

#include <sys/socket.h>

#include "caligo/protocol/can_socket.hpp"

namespace caligo::firmware {
namespace {

// The firmware behind a CAN socketpair: the host's control and heartbeat frames set its mode,
// blank and step and feed its watchdog; it answers with PROJ_STATUS.
TEST(FirmwareCan, ControlPlaneOverASocketpair) {
  int fds[2];
  ASSERT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds), 0);
  protocol::CanSocket host = protocol::CanSocket::adopt(fds[0], "can0");
  protocol::CanSocket node = protocol::CanSocket::adopt(fds[1], "can0");
  FirmwareConfig cfg;
  cfg.can_node = 3;
  ProjectorFirmware fw(cfg);
  host.send(protocol::encode_control(3, {1, true, 2, 1, 250}));
  host.send(protocol::encode_control(4, {0, false, 5, 2, 100}));  // another projector's
  host.send(protocol::encode_heartbeat(3, {42, 1000}));
  can_frame bad = protocol::encode_heartbeat(3, {1, 2});
  bad.can_dlc = 2;
  host.send(bad);
  int taken = 0;
  while (auto f = node.receive(std::chrono::milliseconds(50))) taken += fw.handle_can(*f, 5 * kMs);
  EXPECT_EQ(taken, 2);
  EXPECT_TRUE(fw.blanked());
  EXPECT_EQ(fw.intensity_step(), 2);
  EXPECT_EQ(fw.status().frames_rejected, 1u);
  node.send(fw.status_can());
  const auto reply = host.receive(std::chrono::milliseconds(50));
  ASSERT_TRUE(reply);
  const protocol::DecodedCan d = protocol::decode_can(*reply);
  EXPECT_EQ(d.kind, protocol::CanMessage::status);
  EXPECT_EQ(d.node, 3);
  EXPECT_EQ(d.status.state, protocol::ProjectorState::blanked);
  EXPECT_EQ(d.status.heartbeat_echo, 42);
  // The watchdog follows the control plane's timeout (250 ms): heartbeats keep it up.
  host.send(protocol::encode_control(3, {1, false, 2, 2, 250}));
  while (auto f = node.receive(std::chrono::milliseconds(10))) fw.handle_can(*f, 10 * kMs);
  fw.tick(200 * kMs);
  EXPECT_FALSE(fw.blanked());
  fw.tick(261 * kMs);
  EXPECT_TRUE(fw.blanked());
}

}  // namespace
}  // namespace caligo::firmware
