// The projector behind a stream: one host served on a transport (TCP, a Unix socket, a
// socketpair), as `caligo projectord` serves each host that connects. The host's bytes go into
// the firmware as they arrive (ProjectorFirmware::receive), its replies go back, and its fields
// run on the steady clock at the firmware's field period (FieldClock: a vertical sync each
// field, 1 kHz ticks between for the watchdog). What happens is told to the caller through plain
// function pointers with a context, as a firmware's hooks are (no heap, no exceptions inside).
#pragma once

#include <atomic>
#include <cstdint>
#include <ostream>
#include <string>

#include "caligo/firmware/projector_firmware.hpp"
#include "caligo/protocol/transport.hpp"

namespace caligo::firmware {

// Each hook is optional (null: not told).
struct ProjectorServeEvents {
  void* context = nullptr;
  // A whole frame received; `dropped` when the lossy-link fault dropped it unread.
  void (*frame)(void* context, const protocol::Decoded& frame, bool dropped) = nullptr;
  // A vertical sync: the field now being drawn and the id of the list it draws.
  void (*field)(void* context, std::uint32_t field, std::uint32_t list_id) = nullptr;
  // The watchdog blanked the beam in `field`, after `silence_ns` of host silence.
  void (*watchdog)(void* context, std::uint32_t field, std::uint64_t silence_ns) = nullptr;
};

// A fault for tests of the host's recovery: every Nth frame received is dropped (0: none). The
// count runs on across hosts.
struct ProjectorServeFaults {
  std::uint32_t drop_every = 0;
};

// What the server saw, summed over every host it served.
struct ProjectorServeCounts {
  std::uint64_t frames_received = 0;  // whole frames, dropped ones included
  std::uint64_t frames_dropped = 0;
  std::uint64_t fields_in_colour = 0;  // fields whose list had a lit point that was not white
};

// Serves one host on `link` until it goes or `stop` is set. Returns how it went (the transport's
// error, e.g. the peer closed), empty when stopped. `fw` keeps its state across hosts, as a
// projector does when its host reconnects.
std::string serve_projector(protocol::Transport& link, ProjectorFirmware& fw,
                            const std::atomic<bool>& stop, const ProjectorServeFaults& faults,
                            ProjectorServeCounts& counts, const ProjectorServeEvents& events = {});

// A listener's hosts, one at a time, as `caligo projectord` serves them: each host accepted is
// served by `serve(context, link)` (serve_projector, serve_ether_dream, ...), which returns how
// it went; then the next, until `stop` is set or, with `once`, after the first. The listener is
// polled every 200 ms, so `stop` is seen within that. `connected` and `gone` (optional) are told
// each host's name and how it went. Returns the number of hosts served.
struct HostEvents {
  void* context = nullptr;
  void (*connected)(void* context, const std::string& host) = nullptr;
  void (*gone)(void* context, const std::string& why) = nullptr;
};
using ServeHost = std::string (*)(void* context, protocol::StreamTransport& link);
int serve_hosts(protocol::StreamListener& listener, const std::atomic<bool>& stop, bool once,
                ServeHost serve, void* serve_context, const HostEvents& events = {});

// The events as text lines into `log` (`projectord --log`, docs/command-line.md): "frame TYPE seq
// N" (or "dropped ..."), "field N list ID", "watchdog blank field N after T ms of host silence";
// "host NAME connected", "host gone[: WHY]". None when `log` is not good (not open).
ProjectorServeEvents log_projector_events(std::ostream& log);
HostEvents log_host_events(std::ostream& log);

}  // namespace caligo::firmware
