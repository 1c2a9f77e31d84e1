// `caligo projectord`: the emulated projector (firmware stub) behind a TCP listener.
// `caligo send`: drives a projector with the calligraphic fields of the scheduler.
#include "projector_commands.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include "caligo/calligraphic/display_list.hpp"
#include "caligo/core/scheduler.hpp"
#include "caligo/firmware/projector_firmware.hpp"
#include "caligo/firmware/usb_device.hpp"
#include "caligo/protocol/transport.hpp"
#include "caligo/protocol/usb_transport.hpp"
#include "calligraphic_command.hpp"
#include "condition_args.hpp"
#include "display_command.hpp"

namespace caligo::cli {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop = true;
}

std::uint64_t now_ns() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
          .count());
}

// "HOST:PORT" (listen) with the port allowed to be 0.
std::pair<std::string, int> host_port(const std::string& option, const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0) {
    throw UsageError(option + ": give HOST:PORT, e.g. 127.0.0.1:7700");
  }
  int port = -1;
  try {
    std::size_t used = 0;
    port = std::stoi(text.substr(colon + 1), &used);
    if (used != text.size() - colon - 1) port = -1;
  } catch (const std::exception&) {
    port = -1;
  }
  if (port < 0 || port > 65535) throw UsageError(option + ": port must lie in 0..65535");
  return {text.substr(0, colon), port};
}

}  // namespace

namespace {

// The projector's own counts at exit, as both kinds of projectord print them.
void add_status(Json& out, const protocol::Status& s) {
  out["fields"] = s.field;
  out["fields_drawn"] = s.fields_drawn;
  out["current_list"] = s.current_list;
  out["frames_rejected"] = s.frames_rejected;
  out["lists_lost"] = s.lists_lost;
  out["watchdog_blanks"] = s.watchdog_blanks;
}

// `projectord --usb-vid/--usb-pid`: the firmware behind a USB device emulated with umockdev, its
// fields at 60 Hz, until SIGINT/SIGTERM (or, with --once, until the host lets the device go).
void serve_usb(const std::string& vid, const std::string& pid, const std::string& device_file,
               const std::string& log_path, bool once, bool json) {
  if (vid.empty() || pid.empty()) throw UsageError("--usb-vid and --usb-pid go together");
  protocol::UsbDeviceId id;
  try {
    id = protocol::parse_usb_id(vid + ":" + pid);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--usb-vid/--usb-pid: ") + e.what());
  }
  if (!firmware::EmulatedUsbProjector::available()) {
    throw UsageError(
        "--usb-vid: the emulated USB device needs umockdev: run 'umockdev-wrapper caligo "
        "projectord ...'");
  }
  std::unique_ptr<firmware::EmulatedUsbProjector> device;
  try {
    device = std::make_unique<firmware::EmulatedUsbProjector>(id.vendor, id.product);
  } catch (const std::exception& e) {
    throw UsageError(std::string("--usb-vid: ") + e.what());
  }
  if (!device_file.empty()) {
    std::ofstream f(device_file);
    f << device->root_dir() << "\n";
    if (!f) throw UsageError("--device-file: cannot write " + device_file);
  }
  std::ofstream log;
  if (!log_path.empty()) {
    log.open(log_path);
    if (!log) throw UsageError("--log: cannot write " + log_path);
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const auto period = std::chrono::nanoseconds(firmware::FirmwareConfig{}.field_period_ns);
  auto next_sync = Clock::now() + period;
  while (!g_stop) {
    std::this_thread::sleep_until(next_sync);
    next_sync += period;
    device->vsync();
    if (log) {
      device->with_firmware([&](firmware::ProjectorFirmware& fw) {
        log << "field " << fw.field() << " list " << fw.executing_list_id() << "\n";
      });
    }
    if (once && device->interface_releases() > 0) break;
  }
  protocol::Status s;
  device->with_firmware([&](firmware::ProjectorFirmware& fw) { s = fw.status(); });
  Json out;
  out["usb"] = protocol::to_string(id);
  out["devnode"] = device->devnode();
  out["out_bytes"] = device->out_bytes();
  out["in_bytes"] = device->in_bytes();
  add_status(out, s);
  print_result(out, json);
}

}  // namespace

void add_projectord_command(CLI::App& app) {
  struct Args {
    std::string listen = "127.0.0.1:7700";
    bool allow_remote = false;
    bool once = false;
    std::string port_file, log;
    std::string usb_vid, usb_pid, device_file;
    int drop_every = 0;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "projectord",
      "the emulated projector: the firmware stub behind a TCP listener (or an emulated USB "
      "device), drawing at 60 fields/s");
  cmd->add_option("--listen", args->listen, "HOST:PORT to listen on (port 0: any free port)")
      ->capture_default_str();
  cmd->add_flag("--allow-remote", args->allow_remote,
                "listen on an address other than loopback (127.0.0.1)");
  cmd->add_flag("--once", args->once, "exit when the first host disconnects");
  cmd->add_option("--port-file", args->port_file, "write the port listened on to this file");
  cmd->add_option("--log", args->log, "log every frame received and every field to this file");
  cmd->add_option("--usb-vid", args->usb_vid,
                  "serve as a USB device with this vendor id (hex) instead of TCP; needs "
                  "umockdev-wrapper (docs/command-line.md)");
  cmd->add_option("--usb-pid", args->usb_pid, "the USB device's product id (hex)");
  cmd->add_option("--device-file", args->device_file,
                  "with --usb-vid: write the emulated device's UMOCKDEV_DIR to this file");
  cmd->add_option("--drop-every", args->drop_every,
                  "a lossy link, for tests: drop every Nth frame received (0: none)")
      ->check(CLI::Range(0, 1000000));
  cmd->add_flag("--json", args->json, "print the summary at exit as JSON");
  cmd->callback([args] {
    if (!args->usb_vid.empty() || !args->usb_pid.empty()) {
      serve_usb(args->usb_vid, args->usb_pid, args->device_file, args->log, args->once, args->json);
      return;
    }
    // (Plain variables, not a structured binding: clang 14 cannot capture those in a lambda.)
    const std::pair<std::string, int> where = host_port("--listen", args->listen);
    const std::string host = where.first;
    const int port = where.second;
    if (host != "127.0.0.1" && !args->allow_remote) {
      throw UsageError("--listen: " + host + " is not loopback; add --allow-remote to serve it");
    }
    protocol::StreamListener listener = [&] {
      try {
        return protocol::StreamListener::tcp(host, port);
      } catch (const protocol::TransportError& e) {
        throw UsageError(std::string("--listen: ") + e.what());
      }
    }();
    if (!args->port_file.empty()) {
      std::ofstream f(args->port_file);
      f << listener.port() << "\n";
      if (!f) throw UsageError("--port-file: cannot write " + args->port_file);
    }
    std::ofstream log;
    if (!args->log.empty()) {
      log.open(args->log);
      if (!log) throw UsageError("--log: cannot write " + args->log);
    }
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    firmware::ProjectorFirmware fw;
    const auto period = std::chrono::nanoseconds(firmware::FirmwareConfig{}.field_period_ns);
    int hosts = 0;
    std::uint64_t received = 0, dropped = 0;
    std::vector<std::uint8_t> buf(64 * 1024);
    while (!g_stop) {
      std::unique_ptr<protocol::StreamTransport> link = listener.accept(200ms);
      if (!link) continue;
      ++hosts;
      if (log) log << "host " << link->name() << " connected\n";
      protocol::FrameReader reader;
      auto next_sync = Clock::now() + period;
      try {
        while (!g_stop) {
          const auto wait =
              std::chrono::duration_cast<std::chrono::milliseconds>(next_sync - Clock::now());
          const std::size_t n = link->receive(buf, std::max(wait, 0ms));
          if (n > 0) {
            reader.feed(std::span(buf.data(), n));
            std::size_t rejected = reader.rejected();
            while (auto d = reader.next()) {
              if (reader.rejected() != rejected) fw.reject(reader.last_rejection());
              rejected = reader.rejected();
              if (args->drop_every > 0 && ++received % args->drop_every == 0) {
                if (log)
                  log << "dropped " << protocol::to_string(d->header.type) << " seq "
                      << d->header.sequence << "\n";
                ++dropped;
                continue;
              }
              fw.handle(*d, now_ns());
              if (log) {
                log << "frame " << protocol::to_string(d->header.type) << " seq "
                    << d->header.sequence << "\n";
              }
            }
            if (reader.rejected() != rejected) fw.reject(reader.last_rejection());
          }
          if (Clock::now() >= next_sync) {
            fw.vsync(now_ns());
            next_sync += period;
            if (log) log << "field " << fw.field() << " list " << fw.executing_list_id() << "\n";
          }
          if (!fw.replies().empty()) {
            link->send(fw.replies());
            fw.clear_replies();
          }
        }
      } catch (const protocol::TransportError& e) {
        if (log) log << "host gone: " << e.what() << "\n";
      }
      if (args->once) break;
    }
    const protocol::Status s = fw.status();
    Json out;
    out["port"] = listener.port();
    out["hosts"] = hosts;
    out["frames_dropped"] = dropped;
    add_status(out, s);
    print_result(out, args->json);
  });
}

void add_send_command(CLI::App& app) {
  struct Args {
    ConditionArgs conditions;
    std::string projector;
    std::string display = "default";
    int frames = 60;
    int channel = -1;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "send",
      "drive a projector: each frame's calligraphic field as a display list over the protocol, "
      "committed for the next field, at 60 fields/s");
  args->conditions.add(*cmd);
  cmd->add_option("--projector", args->projector, "tcp://HOST:PORT of the projector")->required();
  cmd->add_option("--display", args->display, "display file or 'default' (as calligraphic)")
      ->capture_default_str();
  cmd->add_option("--frames", args->frames, "fields to send")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--channel", args->channel, "channel index (default: the centre one)");
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->callback([args] {
    const std::string tcp = "tcp://", usb = "usb://";
    const bool over_usb = args->projector.rfind(usb, 0) == 0;
    if (!over_usb && args->projector.rfind(tcp, 0) != 0) {
      throw UsageError("--projector: give tcp://HOST:PORT or usb://VVVV:PPPP");
    }
    std::string host;
    int port = 0;
    protocol::UsbDeviceId usb_id;
    if (over_usb) {
      try {
        usb_id = protocol::parse_usb_id(args->projector.substr(usb.size()));
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--projector: ") + e.what());
      }
    } else {
      const std::pair<std::string, int> where =
          host_port("--projector", args->projector.substr(tcp.size()));
      host = where.first;
      port = where.second;
      if (port == 0) throw UsageError("--projector: port must lie in 1..65535");
    }

    // The field: the scheduler's calligraphic lights of one channel, as the calligraphic command
    // builds them (over the displayed background at each light).
    PipelineSetup setup = args->conditions.resolve();
    const raster::DisplayProfile display = display_from_option(args->display);
    const calligraphic::CalligraphicProjector projector = projector_from_option(args->display);
    setup.channels = channels_of_display(display, args->conditions.channels);
    const int ch = args->channel < 0 ? static_cast<int>(setup.channels.size()) / 2 : args->channel;
    if (ch >= static_cast<int>(setup.channels.size())) {
      throw UsageError("--channel: there are " + std::to_string(setup.channels.size()) +
                       " channels (0.." + std::to_string(setup.channels.size() - 1) + ")");
    }
    const LightpointScheduler scheduler(setup.scene, setup.channels);
    const FrameSchedule schedule = scheduler.schedule(setup.conditions.frame(setup.eye));
    const auto& lights = schedule.channels[ch].calligraphic;
    const std::vector<double> background =
        displayed_backgrounds(setup, display, setup.channels[ch], lights);
    const calligraphic::DisplayListBuilder builder(projector, *setup.threshold);
    const calligraphic::Field field = builder.build(setup.channels[ch], lights, background);
    std::vector<protocol::WirePoint> points;
    for (const calligraphic::FieldPoint& p : field.points) {
      points.push_back({p.dac_x, p.dac_y, p.code, false});
    }
    if (points.empty()) points.push_back({0, 0, 0, true});  // an empty field: the beam parked

    std::unique_ptr<protocol::Transport> link;
    try {
      if (over_usb) {
        link = protocol::UsbTransport::open(usb_id);
      } else {
        link = protocol::StreamTransport::connect_tcp(host, port);
      }
    } catch (const protocol::TransportError& e) {
      throw UsageError(std::string("--projector: ") + e.what());
    }
    protocol::FrameReader reader;
    std::vector<std::uint8_t> buf(64 * 1024);
    std::uint32_t seq = 1;
    std::map<std::uint32_t, Clock::time_point> commit_sent;  // commit sequence → when
    std::map<std::uint32_t, std::uint32_t> commit_list;      // commit sequence → list id
    std::vector<double> latency;
    int retransmits = 0;
    std::set<std::uint32_t> acked_lists;  // list ids whose commit was acknowledged
    std::vector<std::uint32_t> refused;   // list ids whose commit was NAKed
    std::map<std::uint32_t, int> resent;  // list id → times sent again
    std::optional<protocol::Status> last_status;
    std::set<std::uint32_t> executed;  // list ids the projector's STATUS showed being drawn
    std::optional<protocol::Capabilities> caps;
    const auto pump = [&](std::chrono::milliseconds timeout) {
      const std::size_t n = link->receive(buf, timeout);
      if (n == 0) return;
      reader.feed(std::span(buf.data(), n));
      while (auto d = reader.next()) {
        if (const auto* a = std::get_if<protocol::Ack>(&d->message)) {
          const auto it = commit_sent.find(a->sequence);
          if (it != commit_sent.end()) {
            latency.push_back(std::chrono::duration<double>(Clock::now() - it->second).count());
            commit_sent.erase(it);
            acked_lists.insert(commit_list[a->sequence]);
          }
        } else if (const auto* k = std::get_if<protocol::Nak>(&d->message)) {
          const auto it = commit_list.find(k->sequence);
          if (commit_sent.erase(k->sequence) && it != commit_list.end()) {
            refused.push_back(it->second);
          }
        } else if (const auto* s = std::get_if<protocol::Status>(&d->message)) {
          last_status = *s;
          if (s->current_list != 0) executed.insert(s->current_list);
        } else if (const auto* c = std::get_if<protocol::Capabilities>(&d->message)) {
          caps = *c;
        }
      }
    };
    link->send(protocol::encode_frame(protocol::Hello{1, 1}, seq++));
    for (int i = 0; i < 100 && !caps; ++i) pump(10ms);
    if (!caps || caps->version != 1) {
      throw UsageError("--projector: no CAPABILITIES answer for protocol version 1");
    }
    if (points.size() > caps->max_points) {
      throw UsageError("the field has " + std::to_string(points.size()) +
                       " points, the projector takes at most " + std::to_string(caps->max_points));
    }
    const std::size_t per_chunk = std::max<std::size_t>(
        1, (std::min<std::size_t>(caps->max_chunk_payload, protocol::kMaxPayload) -
            protocol::kChunkHeadSize) /
               protocol::kPointSize);
    // A refused commit (its list arrived incomplete or corrupt, or no answer came) is sent again,
    // chunks and commit, up to twice while no newer list has been sent; after that, or once a
    // newer list has gone out, it counts as lost.
    constexpr int kMostRetransmits = 2;
    std::uint32_t newest = 0;
    const auto send_list = [&](std::uint32_t id) {
      const std::uint32_t field_now = last_status ? last_status->field : 0;
      std::uint32_t commit_seq = 0;
      std::vector<std::uint8_t> out =
          protocol::encode_display_list(points, id, field_now + 1, per_chunk, seq, &commit_seq);
      commit_sent[commit_seq] = Clock::now();
      commit_list[commit_seq] = id;
      const auto s = protocol::encode_frame(protocol::StatusRequest{}, seq++);
      out.insert(out.end(), s.begin(), s.end());
      link->send(out);
    };
    const auto resend_refused = [&] {
      // A commit unanswered for 10 ms (it, or its ACK, was lost) is treated as refused.
      const auto now = Clock::now();
      for (auto it = commit_sent.begin(); it != commit_sent.end();) {
        if (now - it->second > 10ms) {
          refused.push_back(commit_list[it->first]);
          it = commit_sent.erase(it);
        } else {
          ++it;
        }
      }
      while (!refused.empty()) {
        const std::uint32_t id = refused.back();
        refused.pop_back();
        if (id == newest && resent[id] < kMostRetransmits && !acked_lists.count(id)) {
          ++resent[id];
          ++retransmits;
          send_list(id);
        }
      }
    };
    const auto start = Clock::now();
    auto tick = start;
    for (int k = 1; k <= args->frames; ++k) {
      const auto id = static_cast<std::uint32_t>(k);
      // Follow the projector's field clock: while the last list still waits for its field,
      // a new commit would supersede it (the host is not genlocked to the projector).
      const auto give_up = Clock::now() + 50ms;
      auto ask = Clock::now();
      while (last_status && last_status->pending_list != 0 && Clock::now() < give_up) {
        if (Clock::now() >= ask) {
          link->send(protocol::encode_frame(protocol::StatusRequest{}, seq++));
          ask = Clock::now() + 2ms;
        }
        pump(1ms);
      }
      newest = id;
      send_list(id);
      tick += std::chrono::microseconds(16667);
      while (Clock::now() < tick) {
        pump(std::chrono::duration_cast<std::chrono::milliseconds>(tick - Clock::now()) + 1ms);
        resend_refused();
      }
    }
    // The last answers, and the projector's own count.
    const auto until = Clock::now() + 200ms;
    while (Clock::now() < until && (!commit_sent.empty() || !refused.empty())) {
      pump(10ms);
      resend_refused();
    }
    // Until the projector shows the last list drawn (or a few fields have passed).
    const auto last_id = static_cast<std::uint32_t>(args->frames);
    const auto status_until = Clock::now() + 300ms;
    while (Clock::now() < status_until && !(last_status && last_status->current_list == last_id &&
                                            last_status->pending_list == 0)) {
      link->send(protocol::encode_frame(protocol::StatusRequest{}, seq++));
      pump(5ms);
    }
    // Lost: lists never acknowledged, whatever was tried.
    const int acked = static_cast<int>(acked_lists.size());
    const int lost = args->frames - acked;
    std::sort(latency.begin(), latency.end());
    const auto at = [&](double q) {
      return latency.empty()
                 ? 0.0
                 : latency[static_cast<std::size_t>(q * static_cast<double>(latency.size() - 1))];
    };
    Json out;
    out["projector"] = args->projector;
    out["points_per_list"] = points.size();
    out["frames_sent"] = args->frames;
    out["frames_acked"] = acked;
    out["frames_executed"] = executed.size();
    out["projector_fields_drawn"] = last_status ? last_status->fields_drawn : 0;
    out["retransmits"] = retransmits;
    out["lost"] = lost;
    out["latency_p50_s"] = at(0.5);
    out["latency_p99_s"] = at(0.99);
    out["projector_lists_lost"] = last_status ? last_status->lists_lost : 0;
    out["projector_frames_rejected"] = last_status ? last_status->frames_rejected : 0;
    out["elapsed_s"] = std::chrono::duration<double>(Clock::now() - start).count();
    out["conditions"] = conditions_json(setup);
    print_result(out, args->json);
  });
}

}  // namespace caligo::cli
