// The projector's serve loop (firmware/projector_server.hpp) under a socketpair, and the link
// factory (host/link_factory.hpp) and display setup (host/display_setup.hpp) that every command
// opens its projectors and display with: their errors, word for word as the command line shows
// them, and a tcp:// URL served by the loop drawing the host's lists by id.
#include "caligo/host/link_factory.hpp"

#include <sys/socket.h>

#include <array>
#include <atomic>
#include <map>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>
#include <array>

#include "caligo/firmware/projector_server.hpp"
#include "caligo/host/display_setup.hpp"
#include "caligo/host/projector_link.hpp"

namespace caligo::host {
namespace {

using namespace std::chrono_literals;
using protocol::WirePoint;

// The projector's own ledger, from the serve loop's events: the lists it drew (by id, with the
// field each first appeared in) and every frame it dropped, by sequence number.
struct Ledger {
  std::mutex lock;
  std::map<std::uint32_t, std::uint32_t> first_field_of_list;
  std::vector<std::uint32_t> dropped_sequences;
  std::uint64_t frames = 0;

  firmware::ProjectorServeEvents events() {
    firmware::ProjectorServeEvents e;
    e.context = this;
    e.frame = [](void* c, const protocol::Decoded& d, bool dropped) {
      auto& l = *static_cast<Ledger*>(c);
      const std::lock_guard g(l.lock);
      ++l.frames;
      if (dropped) l.dropped_sequences.push_back(d.header.sequence);
    };
    e.field = [](void* c, std::uint32_t field, std::uint32_t list) {
      auto& l = *static_cast<Ledger*>(c);
      const std::lock_guard g(l.lock);
      if (list != 0) l.first_field_of_list.emplace(list, field);
    };
    return e;
  }
  bool drew(std::uint32_t id) {
    const std::lock_guard g(lock);
    return first_field_of_list.count(id) > 0;
  }
};

// Both ends of an AF_UNIX stream socketpair as transports.
std::pair<std::unique_ptr<protocol::Transport>, std::unique_ptr<protocol::Transport>>
socket_pair() {
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM, 0, fds) != 0) throw std::runtime_error("socketpair");
  return {protocol::StreamTransport::adopt(fds[0], "host end"),
          protocol::StreamTransport::adopt(fds[1], "projector end")};
}

std::vector<WirePoint> list_of(std::uint32_t k, bool coloured) {
  std::vector<WirePoint> p(4);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p[i].x = static_cast<std::int16_t>(1000 * (i + 1));
    p[i].y = static_cast<std::int16_t>(-500 * static_cast<int>(k % 7));
    p[i].code = 20000;
    if (coloured) p[i].gun = {protocol::kFullGun, 0, 0};
  }
  return p;
}

// Every list the host saw drawn, the served projector drew (its own ledger, by id), and the host
// counted every list the projector drew: the two ledgers agree list by list.
TEST(ServeProjector, DrawsTheHostsListsByIdOverASocketpair) {
  auto [host_end, projector_end] = socket_pair();
  firmware::ProjectorFirmware fw;
  std::atomic<bool> stop{false};
  firmware::ProjectorServeCounts counts;
  Ledger ledger;
  std::string gone = "not returned";
  std::thread projector([&] {
    gone = firmware::serve_projector(*projector_end, fw, stop, {}, counts, ledger.events());
  });
  std::vector<std::uint32_t> host_drawn;
  {
    ProjectorLink link(std::move(host_end));
    for (std::uint32_t k = 1; k <= 12; ++k) {
      const std::uint32_t id = link.commit(list_of(k, k > 6));
      if (link.wait_drawn(id, 500ms)) host_drawn.push_back(id);
    }
    link.finish(200ms);
  }  // the host's end closed: the loop returns how it went
  projector.join();
  EXPECT_NE(gone.find("closed"), std::string::npos) << gone;
  ASSERT_EQ(host_drawn.size(), 12u);
  for (const std::uint32_t id : host_drawn) EXPECT_TRUE(ledger.drew(id)) << "list " << id;
  for (const auto& [id, field] : ledger.first_field_of_list) {
    EXPECT_NE(std::find(host_drawn.begin(), host_drawn.end(), id), host_drawn.end())
        << "the projector drew list " << id << " in field " << field << ", the host never saw it";
  }
  EXPECT_EQ(counts.frames_dropped, 0u);
  EXPECT_EQ(counts.frames_received, ledger.frames);
  EXPECT_GT(counts.fields_in_colour, 0u);  // lists 7..12 are red
}

// The lossy-link fault drops exactly every third frame received, and says which; `stop` ends the
// loop with an empty reason.
TEST(ServeProjector, DropsEveryNthFrameAndStopsWhenTold) {
  auto [host_end, projector_end] = socket_pair();
  firmware::ProjectorFirmware fw;
  std::atomic<bool> stop{false};
  firmware::ProjectorServeFaults faults;
  faults.drop_every = 3;
  firmware::ProjectorServeCounts counts;
  Ledger ledger;
  std::string gone = "not returned";
  std::thread projector([&] {
    gone = firmware::serve_projector(*projector_end, fw, stop, faults, counts, ledger.events());
  });
  ProjectorLink link(std::move(host_end));
  for (std::uint32_t k = 1; k <= 10; ++k)
    (void)link.wait_drawn(link.commit(list_of(k, false)), 200ms);
  stop = true;
  projector.join();
  EXPECT_EQ(gone, "");
  EXPECT_GE(counts.frames_received, 10u);
  EXPECT_EQ(counts.frames_dropped, counts.frames_received / 3);
  EXPECT_EQ(ledger.dropped_sequences.size(), counts.frames_dropped);
}

TEST(HostPort, SplitsAndRefusesWithTheCommandLinesWords) {
  const HostPort a = parse_host_port("127.0.0.1:7700");
  EXPECT_EQ(a.host, "127.0.0.1");
  EXPECT_EQ(a.port, 7700);
  EXPECT_EQ(parse_host_port("::1:0").port, 0);  // the last colon splits
  for (const char* bad : {"7700", ":7700"}) {
    try {
      (void)parse_host_port(bad);
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_STREQ(e.what(), "give HOST:PORT, e.g. 127.0.0.1:7700") << bad;
    }
  }
  for (const char* bad : {"h:", "h:65536", "h:-1", "h:12x", "h: 80"}) {
    try {
      (void)parse_host_port(bad);
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_STREQ(e.what(), "port must lie in 0..65535") << bad;
    }
  }
}

std::string link_error(const std::string& url, const DisplaySetup& display) {
  try {
    (void)open_field_link(url, display);
  } catch (const LinkError& e) {
    return std::string("LinkError: ") + e.what();
  } catch (const DisplaySetupError& e) {
    return std::string("DisplaySetupError: ") + e.what();
  }
  return "opened";
}

TEST(LinkFactory, NamesWhatIsWrongWithAUrl) {
  const DisplaySetup display = load_display_setup("default");
  EXPECT_EQ(link_error("ftp://x", display),
            "LinkError: give tcp://HOST:PORT, usb://VVVV:PPPP, etherdream://HOST[:PORT] or "
            "helios://[NAME] (not 'ftp://x')");
  EXPECT_EQ(link_error("tcp://127.0.0.1:0", display), "LinkError: port must lie in 1..65535");
  EXPECT_EQ(link_error("tcp://nowhere", display), "LinkError: give HOST:PORT, e.g. 127.0.0.1:7700");
  EXPECT_EQ(link_error("etherdream://127.0.0.1:0", display),
            "LinkError: port must lie in 1..65535");
  EXPECT_EQ(link_error("etherdream://127.0.0.1:99999", display),
            "LinkError: port must lie in 0..65535");
  EXPECT_NE(link_error("usb://zz:1", display).find("LinkError: "), std::string::npos);
  // Nothing listens on loopback port 1: the connection is refused, and said so.
  EXPECT_NE(link_error("tcp://127.0.0.1:1", display).find("LinkError: "), std::string::npos);
  // A DAC link on a display without a projector is refused before anything is connected.
  const DisplaySetup raster_only =
      parse_display_setup(std::string(raster::default_display_toml()), "raster.toml");
  EXPECT_EQ(link_error("etherdream://127.0.0.1:1", raster_only),
            "DisplaySetupError: raster.toml has no [calligraphic] table");
}

TEST(LinkFactory, MoreUrlsThanChannelsIsRefusedAndMissingOnesLeaveEmptySlots) {
  const DisplaySetup display = load_display_setup("default");
  try {
    (void)open_field_links({"tcp://a:1", "tcp://b:1", "tcp://c:1"}, 2, display);
    ADD_FAILURE();
  } catch (const LinkError& e) {
    EXPECT_STREQ(e.what(), "3 projectors for 2 channels");
  }
  const auto none = open_field_links({}, 3, display);
  ASSERT_EQ(none.size(), 3u);
  for (const auto& l : none) EXPECT_EQ(l, nullptr);
}

// A tcp:// URL opened by the factory, served by projectord's own loop on a listener: the list
// committed through the factory's link is the one the projector drew.
TEST(LinkFactory, ATcpUrlDrivesTheServedProjector) {
  protocol::StreamListener listener = protocol::StreamListener::tcp("127.0.0.1", 0);
  firmware::ProjectorFirmware fw;
  std::atomic<bool> stop{false};
  firmware::ProjectorServeCounts counts;
  Ledger ledger;
  struct Served {
    firmware::ProjectorFirmware* fw;
    const std::atomic<bool>* stop;
    firmware::ProjectorServeCounts* counts;
    firmware::ProjectorServeEvents events;
    static std::string serve(void* self, protocol::StreamTransport& t) {
      auto& s = *static_cast<Served*>(self);
      return firmware::serve_projector(t, *s.fw, *s.stop, {}, *s.counts, s.events);
    }
  } served{&fw, &stop, &counts, ledger.events()};
  std::thread projector(
      [&] { (void)firmware::serve_hosts(listener, stop, true, Served::serve, &served); });
  const auto links = open_field_links({"tcp://127.0.0.1:" + std::to_string(listener.port())}, 2,
                                      load_display_setup("default"));
  ASSERT_NE(links[0], nullptr);
  EXPECT_EQ(links[1], nullptr);
  const std::uint32_t id = links[0]->commit(list_of(1, false));
  EXPECT_TRUE(links[0]->wait_drawn(id, 1000ms));
  stop = true;
  projector.join();
  EXPECT_TRUE(ledger.drew(id));
}

// projectord's accept loop: each host served in turn by the function given, told who came and
// how each went (what the function returned); with `once` it ends after the first.
struct HostRecord {
  std::mutex m;
  std::vector<std::string> came, went;
  firmware::HostEvents events() {
    firmware::HostEvents e;
    e.context = this;
    e.connected = [](void* c, const std::string& host) {
      auto& r = *static_cast<HostRecord*>(c);
      const std::lock_guard lock(r.m);
      r.came.push_back(host);
    };
    e.gone = [](void* c, const std::string& why) {
      auto& r = *static_cast<HostRecord*>(c);
      const std::lock_guard lock(r.m);
      r.went.push_back(why);
    };
    return e;
  }
  std::size_t gone() {
    const std::lock_guard lock(m);
    return went.size();
  }
};

// Reads what the host says first and returns it as how the host went.
std::string says(void*, protocol::StreamTransport& t) {
  std::array<std::uint8_t, 16> buf{};
  for (int i = 0; i < 50; ++i) {
    const std::size_t n = t.receive(buf, 100ms);
    if (n > 0) return "said " + std::string(buf.begin(), buf.begin() + static_cast<long>(n));
  }
  return "said nothing";
}

void host_says(int port, const std::string& text, HostRecord& record, std::size_t gone_before) {
  auto t = protocol::StreamTransport::connect_tcp("127.0.0.1", port);
  t->send(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
  for (int i = 0; i < 100 && record.gone() == gone_before; ++i) std::this_thread::sleep_for(20ms);
  t->close();
}

TEST(ServeHosts, ServesEachHostInTurnAndTellsWhoCameAndHowTheyWent) {
  protocol::StreamListener listener = protocol::StreamListener::tcp("127.0.0.1", 0);
  std::atomic<bool> stop{false};
  HostRecord record;
  int hosts = 0;
  std::thread server([&] {
    hosts = firmware::serve_hosts(listener, stop, false, says, nullptr, record.events());
  });
  host_says(listener.port(), "a", record, 0);
  host_says(listener.port(), "b", record, 1);
  stop = true;
  server.join();
  EXPECT_EQ(hosts, 2);
  ASSERT_EQ(record.came.size(), 2u);
  EXPECT_EQ(record.went, (std::vector<std::string>{"said a", "said b"}));
  EXPECT_FALSE(record.came[0].empty());

  // With `once`: the first host alone, and the loop ends without being stopped.
  HostRecord once;
  std::atomic<bool> never{false};
  std::thread first(
      [&] { hosts = firmware::serve_hosts(listener, never, true, says, nullptr, once.events()); });
  host_says(listener.port(), "c", once, 0);
  first.join();
  EXPECT_EQ(hosts, 1);
  EXPECT_EQ(once.went, (std::vector<std::string>{"said c"}));
}

TEST(DisplaySetup, ReadsEveryTableOfOneFileAndSaysWhatIsMissing) {
  const DisplaySetup d = load_display_setup("default");
  EXPECT_EQ(d.source, "default");
  EXPECT_EQ(d.profile.name, raster::default_display().name);
  ASSERT_TRUE(d.projector);
  ASSERT_TRUE(d.dac);
  EXPECT_EQ(d.dac->point_rate_pps, 30000.0);  // the default DAC's, as its header says
  const DisplaySetup r =
      parse_display_setup(std::string(raster::default_display_toml()), "raster.toml");
  EXPECT_FALSE(r.projector);
  EXPECT_FALSE(r.dac);
  EXPECT_EQ(r.dac_or_default().point_rate_pps, 30000.0);
  try {
    (void)r.require_projector();
    ADD_FAILURE();
  } catch (const DisplaySetupError& e) {
    EXPECT_STREQ(e.what(), "raster.toml has no [calligraphic] table");
  }
  try {
    (void)load_display_setup("/nonexistent/display.toml");
    ADD_FAILURE();
  } catch (const DisplaySetupError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/display.toml: cannot open the display file");
  }
  // A wrong [calligraphic] table is the file's error, named as its parser names it.
  const std::string bad =
      std::string(raster::default_display_toml()) + "\n[calligraphic]\nfield_budget = \"soon\"\n";
  try {
    (void)parse_display_setup(bad, "bad.toml");
    ADD_FAILURE();
  } catch (const DisplaySetupError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.toml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace caligo::host
