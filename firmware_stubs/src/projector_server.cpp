#include "caligo/firmware/projector_server.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <memory>
#include <vector>

#include "caligo/firmware/field_clock.hpp"

namespace caligo::firmware {
namespace {

using Clock = std::chrono::steady_clock;

std::uint64_t now_ns() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
          .count());
}

// Whether the list drawn has a lit point whose guns are not all full (a colour, not white).
bool in_colour(std::span<const protocol::WirePoint> list) {
  constexpr std::array<std::uint16_t, 3> kWhite{protocol::kFullGun, protocol::kFullGun,
                                                protocol::kFullGun};
  return std::any_of(list.begin(), list.end(),
                     [&](const protocol::WirePoint& q) { return !q.blank && q.gun != kWhite; });
}

}  // namespace

std::string serve_projector(protocol::Transport& link, ProjectorFirmware& fw,
                            const std::atomic<bool>& stop, const ProjectorServeFaults& faults,
                            ProjectorServeCounts& counts, const ProjectorServeEvents& events) {
  std::vector<std::uint8_t> buf(64 * 1024);
  protocol::FrameReader reader;
  FieldClock clock(std::chrono::nanoseconds(fw.config().field_period_ns), Clock::now());
  std::uint32_t blanks_seen = fw.status().watchdog_blanks;
  std::string gone;
  try {
    while (!stop) {
      const std::size_t n = link.receive(buf, clock.wait(Clock::now()));
      fw.receive(reader, std::span(buf.data(), n), now_ns(), [&](const protocol::Decoded& d) {
        ++counts.frames_received;
        const bool drop = faults.drop_every > 0 && counts.frames_received % faults.drop_every == 0;
        counts.frames_dropped += drop ? 1 : 0;
        if (events.frame != nullptr) events.frame(events.context, d, drop);
        return !drop;
      });
      const FieldClock::Event e = clock.take(Clock::now());
      if (e == FieldClock::Event::vsync) {
        fw.vsync(now_ns());
        counts.fields_in_colour += in_colour(fw.executing()) ? 1 : 0;
        if (events.field != nullptr) {
          events.field(events.context, fw.field(), fw.executing_list_id());
        }
      } else if (e == FieldClock::Event::tick) {
        fw.tick(now_ns());
      }
      const std::uint32_t blanks = fw.status().watchdog_blanks;
      if (blanks != blanks_seen) {
        blanks_seen = blanks;
        if (events.watchdog != nullptr) {
          events.watchdog(events.context, fw.field(), now_ns() - fw.last_heard_ns());
        }
      }
      if (!fw.replies().empty()) {
        link.send(fw.replies());
        fw.clear_replies();
      }
    }
  } catch (const protocol::TransportError& e) {
    gone = e.what();
  }
  return gone;
}

int serve_hosts(protocol::StreamListener& listener, const std::atomic<bool>& stop, bool once,
                ServeHost serve, void* serve_context, const HostEvents& events) {
  int hosts = 0;
  while (!stop) {
    std::unique_ptr<protocol::StreamTransport> link =
        listener.accept(std::chrono::milliseconds(200));
    if (!link) continue;
    ++hosts;
    if (events.connected != nullptr) events.connected(events.context, link->name());
    const std::string gone = serve(serve_context, *link);
    if (events.gone != nullptr) events.gone(events.context, gone);
    if (once) break;
  }
  return hosts;
}

ProjectorServeEvents log_projector_events(std::ostream& log) {
  ProjectorServeEvents e;
  if (!log) return e;
  e.context = &log;
  e.frame = [](void* c, const protocol::Decoded& d, bool dropped) {
    *static_cast<std::ostream*>(c)
        << (dropped ? "dropped " : "frame ") << protocol::to_string(d.header.type) << " seq "
        << d.header.sequence << "\n";
  };
  e.field = [](void* c, std::uint32_t field, std::uint32_t list) {
    *static_cast<std::ostream*>(c) << "field " << field << " list " << list << "\n";
  };
  e.watchdog = [](void* c, std::uint32_t field, std::uint64_t silence_ns) {
    *static_cast<std::ostream*>(c)
        << "watchdog blank field " << field << " after " << static_cast<double>(silence_ns) * 1e-6
        << " ms of host silence\n";
  };
  return e;
}

HostEvents log_host_events(std::ostream& log) {
  HostEvents e;
  if (!log) return e;
  e.context = &log;
  e.connected = [](void* c, const std::string& host) {
    *static_cast<std::ostream*>(c) << "host " << host << " connected\n";
  };
  e.gone = [](void* c, const std::string& why) {
    *static_cast<std::ostream*>(c) << "host gone" << (why.empty() ? "" : ": " + why) << "\n";
  };
  return e;
}

}  // namespace caligo::firmware
