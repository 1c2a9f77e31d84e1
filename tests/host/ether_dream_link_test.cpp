// EtherDreamLink against the emulated Ether Dream (firmware::serve_ether_dream on the other end of
// an in-process link, its own thread and the steady clock): every list streamed as the DAC's
// points of whole fields, exactly the converter's, in order; a list replaced before its first
// points is lost; blanking stops the DAC; and whatever a DAC says that it should not — a short
// or garbled greeting, a reply answering another command, a reply cut short, an emergency stop
// mid-stream — fails the link with the reason, closes it, and hangs nothing.
#include "caligo/host/ether_dream_link.hpp"

#include <atomic>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

#include "caligo/firmware/ether_dream_dac.hpp"

namespace caligo::host {
namespace {

namespace ed = protocol::ether_dream;
using namespace std::chrono_literals;

// The emulated DAC behind one end, until destroyed; what it received is read after that.
class ServedDac {
 public:
  explicit ServedDac(std::unique_ptr<protocol::Transport> end,
                     firmware::EtherDreamFaults faults = {})
      : end_(std::move(end)) {
    dac_.observe_received(
        [](void* self, const ed::Point& p) {
          static_cast<ServedDac*>(self)->received_.push_back(p);
        },
        this);
    thread_ =
        std::thread([this, faults] { firmware::serve_ether_dream(*end_, dac_, stop_, faults); });
  }
  ~ServedDac() { join(); }
  void join() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  // After join().
  const std::vector<ed::Point>& received() const { return received_; }
  const firmware::EtherDreamDac& dac() const { return dac_; }

 private:
  std::unique_ptr<protocol::Transport> end_;
  firmware::EtherDreamDac dac_;
  std::vector<ed::Point> received_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

std::vector<protocol::WirePoint> field_of(int lights, int seed) {
  const calligraphic::IntensityEncoding enc = calligraphic::default_projector().encoding();
  std::vector<protocol::WirePoint> f;
  for (int k = 0; k < lights; ++k) {
    protocol::WirePoint p;
    p.x = static_cast<std::int16_t>(-20000 + 3000 * k + 17 * seed);
    p.y = static_cast<std::int16_t>(1000 * seed - 500 * k);
    p.code = enc.encode(1e-4 * (1 + k + seed));
    f.push_back(p);
  }
  return f;
}

std::vector<ed::Point> dac_points(const std::vector<protocol::WirePoint>& field) {
  const calligraphic::DacFieldConverter conv(calligraphic::default_dac_model(),
                                             calligraphic::default_projector());
  std::vector<calligraphic::DacPoint> out;
  conv.convert(field, out);
  std::vector<ed::Point> pts;
  for (const calligraphic::DacPoint& p : out)
    pts.push_back({0, p.x, p.y, p.r, p.g, p.b, p.i, 0, 0});
  return pts;
}

TEST(EtherDreamLink, StreamsEachListAsWholeFieldsOfTheDacPoints) {
  auto [host_end, dac_end] = protocol::in_process_pair();
  ServedDac dac(std::move(dac_end));
  EtherDreamLink link(std::move(host_end), calligraphic::default_dac_model(),
                      calligraphic::default_projector());
  const std::vector<std::vector<protocol::WirePoint>> fields = {field_of(5, 1), field_of(8, 2),
                                                                field_of(3, 3)};
  for (const auto& f : fields) {
    const std::uint32_t id = link.commit(f);
    EXPECT_TRUE(link.wait_drawn(id, 500ms)) << id;
  }
  link.finish(500ms);
  EXPECT_EQ(link.failure(), std::nullopt);
  dac.join();
  const LinkStats s = link.stats();
  EXPECT_EQ(s.committed, 3u);
  EXPECT_EQ(s.acked, 3u);
  EXPECT_EQ(s.drawn, 3u);
  EXPECT_EQ(s.lost, 0u);
  // The stream: passes of 500 points, each one of the fields exactly, in commit order (the last
  // may stop part way: the DAC is stopped at the end).
  const std::vector<ed::Point>& got = dac.received();
  std::size_t which = 0;
  std::vector<int> passes(3, 0);
  for (std::size_t at = 0; at + 500 <= got.size(); at += 500) {
    const std::vector<ed::Point> pass(got.begin() + static_cast<std::ptrdiff_t>(at),
                                      got.begin() + static_cast<std::ptrdiff_t>(at + 500));
    while (which < 3 && pass != dac_points(fields[which])) ++which;
    ASSERT_LT(which, 3u) << "pass at point " << at << " is none of the fields (or out of order)";
    ++passes[which];
  }
  for (int p : passes) EXPECT_GE(p, 1);
  EXPECT_EQ(dac.dac().counters().underruns, 0u);
  EXPECT_EQ(dac.dac().counters().overflows, 0u);
  EXPECT_EQ(link.counts().points_sent, got.size());
  // finish() stopped the DAC before closing.
  EXPECT_EQ(dac.dac().status().playback, ed::PlaybackState::idle);
}

TEST(EtherDreamLink, AListReplacedBeforeItsFirstPointsIsLost) {
  auto [host_end, dac_end] = protocol::in_process_pair();
  ServedDac dac(std::move(dac_end));
  EtherDreamLink link(std::move(host_end), calligraphic::default_dac_model(),
                      calligraphic::default_projector());
  ASSERT_TRUE(link.wait_drawn(link.commit(field_of(4, 1)), 500ms));
  // Two lists within microseconds: the second takes the first's place at the next field's start.
  link.commit(field_of(4, 2));
  const std::uint32_t last = link.commit(field_of(4, 3));
  EXPECT_TRUE(link.wait_drawn(last, 500ms));
  EXPECT_EQ(link.stats().lost, 1u);
  link.finish(500ms);
  EXPECT_EQ(link.stats().drawn, 2u);
  EXPECT_EQ(link.stats().lost, 1u);
}

TEST(EtherDreamLink, BlankStopsTheDacAndOnlyBlankIsAParameter) {
  auto [host_end, dac_end] = protocol::in_process_pair();
  ServedDac dac(std::move(dac_end));
  EtherDreamLink link(std::move(host_end), calligraphic::default_dac_model(),
                      calligraphic::default_projector());
  ASSERT_TRUE(link.wait_drawn(link.commit(field_of(4, 1)), 500ms));
  EXPECT_EQ(link.last_status().playback, ed::PlaybackState::playing);
  link.set_parameter(protocol::Parameter::blank, 1);
  for (int k = 0; k < 100 && link.last_status().playback != ed::PlaybackState::idle; ++k) {
    std::this_thread::sleep_for(2ms);
  }
  EXPECT_EQ(link.last_status().playback, ed::PlaybackState::idle);
  link.set_parameter(protocol::Parameter::blank, 0);
  EXPECT_TRUE(link.wait_drawn(link.commit(field_of(4, 2)), 500ms));
  EXPECT_EQ(link.counts().restarts, 1u);
  EXPECT_THROW(link.set_parameter(protocol::Parameter::mode, 1), LinkError);
  link.finish(500ms);
  EXPECT_EQ(link.failure(), std::nullopt);
}

// A point rate changed mid-stream: queued, taken from the next point sent, played; one beyond
// the DAC's rates refused and counted, the stream going on at its own.
TEST(EtherDreamLink, APointRateChangeIsQueuedThenTaken) {
  auto [host_end, dac_end] = protocol::in_process_pair();
  ServedDac dac(std::move(dac_end));
  EtherDreamLink link(std::move(host_end), calligraphic::default_dac_model(),
                      calligraphic::default_projector());
  ASSERT_TRUE(link.wait_drawn(link.commit(field_of(4, 1)), 500ms));
  link.set_point_rate(20000);
  for (int k = 0; k < 100 && link.counts().point_rate != 20000; ++k) link.poll(5ms);
  EXPECT_EQ(link.counts().point_rate, 20000u);
  EXPECT_EQ(link.counts().rate_changes, 1u);
  link.set_point_rate(200000);  // the emulated DAC plays at most 100 000 points/s
  for (int k = 0; k < 100 && link.counts().rates_refused == 0; ++k) link.poll(5ms);
  EXPECT_EQ(link.counts().rates_refused, 1u);
  EXPECT_TRUE(link.wait_drawn(link.commit(field_of(4, 2)), 500ms));
  link.finish(500ms);
  EXPECT_EQ(link.failure(), std::nullopt);
  dac.join();
  EXPECT_EQ(dac.dac().last_point_rate(), 20000u);
  EXPECT_EQ(dac.dac().counters().underruns, 0u);
}

TEST(EtherDreamLink, AnEmergencyStopFailsTheLinkWithItsReason) {
  auto [host_end, dac_end] = protocol::in_process_pair();
  firmware::EtherDreamFaults faults;
  faults.emergency_stop_after_points = 2000;  // in the fifth field
  ServedDac dac(std::move(dac_end), faults);
  EtherDreamLink link(std::move(host_end), calligraphic::default_dac_model(),
                      calligraphic::default_projector());
  link.commit(field_of(4, 1));
  for (int k = 0; k < 200 && !link.failure(); ++k) link.poll(5ms);
  ASSERT_TRUE(link.failure().has_value());
  EXPECT_NE(link.failure()->find("emergency stop"), std::string::npos) << *link.failure();
  // Inert from then on: commits counted, nothing waited for.
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(link.wait_drawn(link.commit(field_of(4, 2)), 1000ms));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 100ms);
  link.finish(100ms);
  EXPECT_EQ(link.stats().lost, link.stats().committed - link.stats().drawn);
}

// A peer that sends `greeting`, then answers the first command with `reply` and reads on until
// the host closes (which it records).
class ScriptedDac {
 public:
  ScriptedDac(std::unique_ptr<protocol::Transport> end, std::vector<std::uint8_t> greeting,
              std::vector<std::uint8_t> reply)
      : end_(std::move(end)) {
    thread_ = std::thread([this, g = std::move(greeting), r = std::move(reply)] {
      std::vector<std::uint8_t> buf(4096);
      try {
        end_->send(g);
        bool answered = false;
        while (!stop_) {
          if (end_->receive(buf, 1ms) > 0 && !answered) {
            if (!r.empty()) end_->send(r);
            answered = true;
          }
        }
      } catch (const protocol::TransportError&) {
        closed_ = true;
      }
    });
  }
  ~ScriptedDac() {
    stop_ = true;
    thread_.join();
  }
  bool closed() const { return closed_; }

 private:
  std::unique_ptr<protocol::Transport> end_;
  std::atomic<bool> stop_{false}, closed_{false};
  std::thread thread_;
};

std::vector<std::uint8_t> response(ed::Response r, std::uint8_t command) {
  std::vector<std::uint8_t> out;
  ed::encode_response(out, ed::DacResponse{r, command, ed::DacStatus{}});
  return out;
}

std::string failure_of(std::vector<std::uint8_t> greeting, std::vector<std::uint8_t> reply,
                       bool* closed = nullptr) {
  auto [host_end, dac_end] = protocol::in_process_pair();
  ScriptedDac dac(std::move(dac_end), std::move(greeting), std::move(reply));
  EtherDreamLinkOptions o;
  o.greeting_timeout = 100ms;
  o.reply_timeout = 100ms;
  std::string what;
  try {
    EtherDreamLink link(std::move(host_end), calligraphic::default_dac_model(),
                        calligraphic::default_projector(), o);
    link.commit(field_of(3, 1));
    for (int k = 0; k < 100 && !link.failure(); ++k) link.poll(5ms);
    what = link.failure().value_or("no failure");
    link.finish(10ms);
  } catch (const LinkError& e) {
    what = std::string("LinkError: ") + e.what();
  }
  for (int k = 0; k < 100 && closed != nullptr && !dac.closed(); ++k) {
    std::this_thread::sleep_for(1ms);
  }
  if (closed != nullptr) *closed = dac.closed();
  return what;
}

TEST(EtherDreamLink, WhatADacShouldNotSayIsReportedAndTheLinkClosed) {
  const std::vector<std::uint8_t> greeting = response(ed::Response::ack, '?');
  // A greeting cut short, and one that is not a reply.
  std::vector<std::uint8_t> short_greeting(greeting.begin(), greeting.end() - 1);
  EXPECT_NE(failure_of(short_greeting, {}).find("no greeting from the DAC within 100 ms"),
            std::string::npos)
      << failure_of(short_greeting, {});
  std::vector<std::uint8_t> garbage(22, 'x');
  EXPECT_NE(failure_of(garbage, {}).find("the DAC's greeting"), std::string::npos)
      << failure_of(garbage, {});
  // A reply answering another command than the prepare sent.
  bool closed = false;
  const std::string wrong = failure_of(greeting, response(ed::Response::ack, 'b'), &closed);
  EXPECT_NE(wrong.find("bad reply from the DAC"), std::string::npos) << wrong;
  EXPECT_NE(wrong.find("answered 'b' to 'p'"), std::string::npos) << wrong;
  EXPECT_TRUE(closed);
  // A reply cut short, then nothing.
  std::vector<std::uint8_t> cut = response(ed::Response::ack, 'p');
  cut.resize(10);
  closed = false;
  const std::string silent = failure_of(greeting, cut, &closed);
  EXPECT_NE(silent.find("no reply to prepare within 100 ms"), std::string::npos) << silent;
  EXPECT_TRUE(closed);
}

}  // namespace
}  // namespace caligo::host
