// ProjectorLink against the projector firmware: over the in-process link with every fault a
// link can have (the soak of issue 14), and against `caligo projectord` over TCP, whose watchdog
// runs on its own clock.
#include "caligo/host/projector_link.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "caligo/firmware/projector_firmware.hpp"
#include "caligo/protocol/codec.hpp"
#include "caligo/protocol/crc32c.hpp"

extern char** environ;

namespace caligo::host {
namespace {

using namespace std::chrono_literals;
using protocol::WirePoint;

// The list the host commits as its k-th: 1..97 points (up to four chunks of 32), from k alone,
// so the projector side can tell a right list from a wrong one without the host's memory.
std::vector<WirePoint> list_for(std::uint32_t k) {
  std::mt19937 rng(k);
  std::uniform_int_distribution<int> c(-32767, 32767);
  std::vector<WirePoint> p(1 + k % 97);
  for (WirePoint& q : p) {
    q = {static_cast<std::int16_t>(c(rng)), static_cast<std::int16_t>(c(rng)),
         static_cast<std::uint16_t>(c(rng) + 32767), c(rng) % 5 == 0};
  }
  return p;
}

// A link that drops, corrupts (one byte), duplicates and reorders (swaps with the next) each a
// given share of the frames sent through it — our model of a bad cable, not a stand-in for any
// library.
class ImpairedTransport final : public protocol::Transport {
 public:
  struct Counts {
    std::uint64_t frames = 0, dropped = 0, corrupted = 0, duplicated = 0, reordered = 0;
  };
  ImpairedTransport(std::unique_ptr<protocol::Transport> inner, double share, unsigned seed)
      : inner_(std::move(inner)), share_(share), rng_(seed) {}
  void send(std::span<const std::uint8_t> bytes) override {
    std::vector<std::uint8_t> out;
    while (!bytes.empty()) {
      const protocol::Decoded d = protocol::decode_frame(bytes);
      const std::size_t size = d.status == protocol::DecodeStatus::frame ? d.size : bytes.size();
      std::vector<std::uint8_t> f(bytes.begin(), bytes.begin() + static_cast<long>(size));
      bytes = bytes.subspan(size);
      ++counts_.frames;
      const double u = uniform_(rng_);
      if (u < share_) {
        ++counts_.dropped;
        continue;
      }
      if (u < 2 * share_) {
        ++counts_.corrupted;
        f[std::uniform_int_distribution<std::size_t>(0, f.size() - 1)(rng_)] ^=
            static_cast<std::uint8_t>(1u << std::uniform_int_distribution<int>(0, 7)(rng_));
      }
      if (u >= 2 * share_ && u < 3 * share_) {
        ++counts_.duplicated;
        out.insert(out.end(), f.begin(), f.end());
      }
      if (u >= 3 * share_ && u < 4 * share_ && held_.empty()) {
        ++counts_.reordered;
        held_ = std::move(f);  // sent after the next frame
        continue;
      }
      out.insert(out.end(), f.begin(), f.end());
      out.insert(out.end(), held_.begin(), held_.end());
      held_.clear();
    }
    if (!out.empty()) inner_->send(out);
  }
  std::size_t receive(std::span<std::uint8_t> out, std::chrono::milliseconds timeout) override {
    return inner_->receive(out, timeout);
  }
  void close() override { inner_->close(); }
  [[nodiscard]] std::string name() const override { return "impaired " + inner_->name(); }
  [[nodiscard]] const Counts& counts() const { return counts_; }

 private:
  std::unique_ptr<protocol::Transport> inner_;
  double share_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::vector<std::uint8_t> held_;
  Counts counts_;
};

// The projector firmware on a thread of its own behind one end of a link, its fields as fast as
// it can (a vertical sync after every batch received, or every millisecond). It checks every
// list it draws against list_for(id) and notes which ids it drew: the ground truth the host's
// accounting is checked against.
class BenchProjector {
 public:
  BenchProjector(std::unique_ptr<protocol::Transport> end, std::uint32_t max_id)
      : end_(std::move(end)), drawn_(max_id + 1) {
    for (auto& d : drawn_) d = false;
    thread_ = std::thread([this] { run(); });
  }
  ~BenchProjector() {
    stop_ = true;
    thread_.join();
  }
  [[nodiscard]] bool drew(std::uint32_t id) const { return id < drawn_.size() && drawn_[id]; }
  [[nodiscard]] std::uint64_t wrong() const { return wrong_; }
  [[nodiscard]] std::uint64_t ids_drawn() const {
    return static_cast<std::uint64_t>(std::count(drawn_.begin(), drawn_.end(), true));
  }

 private:
  void run() {
    try {
      serve();
    } catch (const protocol::TransportError&) {
      // the host closed its end: the test is over
    }
  }
  void serve() {
    firmware::FirmwareConfig config;
    config.max_chunk_payload = protocol::kChunkHeadSize + 32 * protocol::kPointSize;
    firmware::ProjectorFirmware fw(config);
    protocol::FrameReader reader;
    std::vector<std::uint8_t> buf(64 * 1024);
    const auto now_ns = [] {
      return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                            std::chrono::steady_clock::now().time_since_epoch())
                                            .count());
    };
    int quiet = 0;
    while (!stop_) {
      const std::size_t n = end_->receive(buf, 1ms);
      if (n > 0) {
        quiet = 0;
        fw.receive(reader, std::span(buf.data(), n), now_ns());
      } else if (reader.pending() > 0 && ++quiet >= 20) {
        reader.drop_partial();  // 20 ms quiet inside a frame: its length was corrupted
      }
      fw.vsync(now_ns());
      const std::span<const WirePoint> drawing = fw.executing();
      const std::uint32_t id = fw.executing_list_id();
      if (!drawing.empty() && id != 0) {
        const std::vector<WirePoint> right = list_for(id);
        if (!std::equal(drawing.begin(), drawing.end(), right.begin(), right.end())) ++wrong_;
        if (id < drawn_.size()) drawn_[id] = true;
      }
      if (!fw.replies().empty()) {
        end_->send(fw.replies());
        fw.clear_replies();
      }
    }
  }

  std::unique_ptr<protocol::Transport> end_;
  std::vector<std::atomic<bool>> drawn_;
  std::atomic<std::uint64_t> wrong_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

std::size_t resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

// The soak: fields committed one after another as fast as the link allows, over an in-process
// link with 5 % each of drop, corruption, duplication and reordering both ways. No wrong list is
// ever drawn; every list the host counts drawn was drawn (the projector's own record); every
// list the projector never drew is among those the host reports lost; the link's resident
// memory stays flat (sampled every 10 000 fields). 20 000 fields here;
// CALIGO_SOAK_FIELDS=216000 runs the hour at 60 Hz (docs/host.md).
TEST(ProjectorLinkSoak, ImpairedInProcessLinkLosesNothingSilently) {
  std::uint32_t fields = 20000;
  if (const char* n = std::getenv("CALIGO_SOAK_FIELDS"))
    fields = static_cast<std::uint32_t>(std::atoi(n));
  ASSERT_GE(fields, 20000u);
  auto [host_end, projector_end] = protocol::in_process_pair();
  auto impaired_up = std::make_unique<ImpairedTransport>(std::move(host_end), 0.05, 1);
  auto impaired_down = std::make_unique<ImpairedTransport>(std::move(projector_end), 0.05, 2);
  const ImpairedTransport* up = impaired_up.get();
  const ImpairedTransport* down = impaired_down.get();
  BenchProjector projector(std::move(impaired_down), fields);
  LinkOptions options;
  options.commit_timeout = 1ms;
  options.status_period = 0ms;
  // HELLO and CAPABILITIES are each direction's first frame, so the seeds decide their fate
  // alone (1 and 2 let both through); the faults start with the lists.
  std::unique_ptr<ProjectorLink> link;
  try {
    link = std::make_unique<ProjectorLink>(
        std::unique_ptr<protocol::Transport>(impaired_up.release()), options);
  } catch (const LinkError& e) {
    FAIL() << "no CAPABILITIES through the impaired link: " << e.what();
  }
  std::vector<std::size_t> rss;
  std::uint64_t seen = 0, seen_but_not_drawn = 0;
  for (std::uint32_t k = 1; k <= fields; ++k) {
    const std::vector<WirePoint> list = list_for(k);
    ASSERT_EQ(link->commit(list), k);
    if (link->wait_drawn(k, 50ms)) {
      ++seen;
      if (!projector.drew(k)) ++seen_but_not_drawn;
    }
    if (k % 10000 == 0) rss.push_back(resident_bytes());
  }
  link->finish(100ms);
  const LinkStats s = link->stats();
  const std::uint64_t never_drawn = fields - projector.ids_drawn();
  std::ostringstream report;
  report << "committed " << s.committed << " acked " << s.acked << " drawn " << s.drawn << " lost "
         << s.lost << " retransmits " << s.retransmits << " refused " << s.refused
         << "; projector drew " << projector.ids_drawn() << " ids; up: " << up->counts().frames
         << " frames, " << up->counts().dropped << " dropped " << up->counts().corrupted
         << " corrupted " << up->counts().duplicated << " duplicated " << up->counts().reordered
         << " reordered; down: " << down->counts().frames << " frames; latency p50 "
         << s.latency_p50_s * 1e6 << " us p99 " << s.latency_p99_s * 1e6 << " us; rss";
  for (const std::size_t r : rss) report << " " << r / 1024 << " KiB";
  std::cout << report.str() << "\n";
  EXPECT_EQ(projector.wrong(), 0u) << report.str();
  EXPECT_EQ(seen_but_not_drawn, 0u) << report.str();
  EXPECT_EQ(s.committed, fields);
  EXPECT_LE(s.drawn, projector.ids_drawn()) << report.str();
  EXPECT_GE(s.lost, never_drawn) << "a list never drawn was not reported lost: " << report.str();
  EXPECT_GE(s.drawn, seen);
  // The faults really happened, both ways, and the link recovered from them.
  for (const ImpairedTransport* t : {up, down}) {
    EXPECT_GT(t->counts().dropped, t->counts().frames / 40);
    EXPECT_GT(t->counts().corrupted, t->counts().frames / 40);
    EXPECT_GT(t->counts().duplicated, t->counts().frames / 40);
    EXPECT_GT(t->counts().reordered, t->counts().frames / 50);
  }
  EXPECT_GT(s.retransmits, 0u);
  EXPECT_GT(s.drawn, fields * 3 / 4) << report.str();
  // Flat: no more than 256 KiB more resident after the first 10 000 fields, whatever the length.
  // (Not under AddressSanitizer, whose quarantine holds freed memory back on purpose; there
  // LeakSanitizer checks the memory instead.)
#if !defined(__SANITIZE_ADDRESS__)
  for (const std::size_t r : rss) EXPECT_LE(r, rss.front() + 256 * 1024) << report.str();
#endif
}

// A projector that goes away mid-run: the link reports the transport's error, stays inert
// (commits counted, and lost; no exception into the frame loop), and what was drawn before
// stands.
TEST(ProjectorLink, AProjectorGoneLeavesTheLinkInertAndItsListsLost) {
  auto [host_end, projector_end] = protocol::in_process_pair();
  auto projector = std::make_unique<BenchProjector>(std::move(projector_end), 100);
  ProjectorLink link(std::move(host_end));
  for (std::uint32_t k = 1; k <= 20; ++k) {
    ASSERT_EQ(link.commit(list_for(k)), k);
    ASSERT_TRUE(link.wait_drawn(k, 500ms)) << k;
  }
  projector.reset();  // its end closed
  for (std::uint32_t k = 21; k <= 30; ++k) {
    EXPECT_NO_THROW(link.commit(list_for(k)));
    EXPECT_FALSE(link.wait_drawn(k, 50ms));
  }
  ASSERT_TRUE(link.failure());
  EXPECT_NE(link.failure()->find("closed"), std::string::npos) << *link.failure();
  EXPECT_THROW(link.set_parameter(protocol::Parameter::blank, 1), LinkError);
  const LinkStats s = link.stats();
  EXPECT_EQ(s.committed, 30u);
  EXPECT_EQ(s.drawn, 20u);
  EXPECT_EQ(s.lost, 10u);
}

// A list the projector holds but does not draw — the host blanked it, or the test pattern is in
// its place — is not counted drawn; once the beam is back it is.
TEST(ProjectorLink, AListHeldButNotOnTheBeamIsNotCountedDrawn) {
  auto [host_end, projector_end] = protocol::in_process_pair();
  BenchProjector projector(std::move(projector_end), 100);
  ProjectorLink link(std::move(host_end));
  link.set_parameter(protocol::Parameter::blank, 1);
  const std::uint32_t a = link.commit(list_for(1));
  EXPECT_FALSE(link.wait_drawn(a, 100ms));
  ASSERT_TRUE(link.last_status());
  EXPECT_EQ(link.last_status()->current_list, a);       // held...
  EXPECT_FALSE(link.last_status()->drawing_current());  // ...not drawn
  link.set_parameter(protocol::Parameter::blank, 0);
  link.set_parameter(protocol::Parameter::mode, 2);
  const std::uint32_t b = link.commit(list_for(2));
  EXPECT_FALSE(link.wait_drawn(b, 100ms));
  EXPECT_EQ(link.last_status()->faults & protocol::Status::kTestPattern,
            protocol::Status::kTestPattern);
  link.set_parameter(protocol::Parameter::mode, 1);
  EXPECT_TRUE(link.wait_drawn(b, 500ms));
  EXPECT_EQ(link.stats().drawn, 1u);
}

// `caligo projectord` as a child process, its log and JSON summary in a folder of its own.
class Daemon {
 public:
  explicit Daemon(const std::string& name) : dir_(std::filesystem::temp_directory_path() / name) {
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    const std::string command = std::string("exec '") + CALIGO_EXE +
                                "' projectord --listen 127.0.0.1:0 --once --json --port-file '" +
                                (dir_ / "port").string() + "' --log '" + (dir_ / "log").string() +
                                "' > '" + (dir_ / "summary.json").string() + "'";
    const char* argv[] = {"/bin/sh", "-c", command.c_str(), nullptr};
    if (posix_spawn(&pid_, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ) != 0) {
      pid_ = -1;
    }
  }
  ~Daemon() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, nullptr, 0);
    }
    std::filesystem::remove_all(dir_);
  }
  // The port, once the daemon listens (0 if it never does).
  int port() const {
    for (int i = 0; i < 500; ++i) {
      std::ifstream f(dir_ / "port");
      int p = 0;
      if (f >> p && p > 0) return p;
      std::this_thread::sleep_for(10ms);
    }
    return 0;
  }
  // Waits for the daemon to exit (it does when the host disconnects: --once) and returns its log.
  std::string finish() {
    if (pid_ > 0) waitpid(pid_, nullptr, 0);
    pid_ = -1;
    std::ifstream f(dir_ / "log");
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  }

 private:
  std::filesystem::path dir_;
  pid_t pid_ = -1;
};

protocol::Status status_now(ProjectorLink& link) {
  // wait_drawn of an id never committed asks for STATUS until the limit.
  link.wait_drawn(0xffffffffu, 30ms);
  return link.last_status().value_or(protocol::Status{});
}

// Through the daemon: heartbeats alone keep the list drawn; silence blanks the beam within the
// watchdog's timeout (here 20 ms, so a watchdog that looked only at the 60 Hz syncs, up to
// 16.7 ms late, shows), measured on the daemon's own clock; the next commit draws again. Nine
// rounds.
TEST(ProjectordWatchdog, BlanksOnItsOwnClockAndHeartbeatsKeepTheListDrawn) {
  Daemon daemon("caligo-watchdog-test-" + std::to_string(getpid()));
  const int port = daemon.port();
  ASSERT_GT(port, 0) << "projectord did not start";
  LinkOptions options;
  options.heartbeat_period = 5ms;
  auto owned = std::make_unique<ProjectorLink>(
      protocol::StreamTransport::connect_tcp("127.0.0.1", port), options);
  ProjectorLink& link = *owned;
  const std::vector<WirePoint> list = list_for(40);
  constexpr int kRounds = 9;
  for (int round = 0; round < kRounds; ++round) {
    // The heartbeats against the default 100 ms timeout (a loaded test machine can stall the
    // host for more than 20 ms), the silence against 20 ms.
    link.set_parameter(protocol::Parameter::watchdog_timeout_ms, 100);
    const std::uint32_t id = link.commit(list);
    ASSERT_TRUE(link.wait_drawn(id, 500ms)) << "round " << round;
    // Heartbeats alone for 300 ms (polling sends one each 5 ms of silence).
    const std::uint64_t drawn_before = status_now(link).fields_drawn;
    const auto until = std::chrono::steady_clock::now() + 300ms;
    while (std::chrono::steady_clock::now() < until) link.poll(1ms);
    const protocol::Status kept = status_now(link);
    EXPECT_EQ(kept.current_list, id);
    EXPECT_EQ(kept.watchdog_blanks, static_cast<std::uint32_t>(round));
    EXPECT_GE(kept.fields_drawn, drawn_before + 12) << "the list was not drawn on heartbeats";
    // Silence, from the PARAM_SET's answer on.
    link.set_parameter(protocol::Parameter::watchdog_timeout_ms, 20);
    std::this_thread::sleep_for(100ms);
    const protocol::Status blanked = status_now(link);
    EXPECT_EQ(blanked.watchdog_blanks, static_cast<std::uint32_t>(round + 1));
  }
  const std::uint32_t back = link.commit(list);
  EXPECT_TRUE(link.wait_drawn(back, 500ms)) << "no list drawn after the watchdog blank";
  owned.reset();  // the host goes: the daemon (--once) exits
  const std::string log = daemon.finish();
  // "watchdog blank field F after X ms of host silence", on the daemon's clock.
  std::vector<double> silence_ms;
  std::istringstream lines(log);
  for (std::string l; std::getline(lines, l);) {
    if (l.rfind("watchdog blank field ", 0) != 0) continue;
    const std::size_t after = l.find(" after "), ms = l.find(" ms of host silence");
    ASSERT_NE(after, std::string::npos) << l;
    ASSERT_NE(ms, std::string::npos) << l;
    silence_ms.push_back(std::stod(l.substr(after + 7, ms - after - 7)));
  }
  ASSERT_EQ(silence_ms.size(), static_cast<std::size_t>(kRounds)) << log.substr(0, 2000);
  for (const double ms : silence_ms) EXPECT_GE(ms, 20.0);
  std::sort(silence_ms.begin(), silence_ms.end());
  // The median, with room for a loaded machine's scheduling (a sync-only watchdog spreads its
  // blanks evenly over 20..36.7 ms: its median of 9 lies above 24 ms 96 times in 100).
  EXPECT_LE(silence_ms[kRounds / 2], 24.0) << "median silence before the blank, ms";
  std::cout << "watchdog blanks after (ms):";
  for (const double ms : silence_ms) std::cout << " " << ms;
  std::cout << "\n";
}

}  // namespace
}  // namespace caligo::host
