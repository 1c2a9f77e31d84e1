// `caligo projectord`: the emulated projector (firmware stub) behind a TCP listener.
// `caligo send`: drives a projector with the calligraphic fields of the scheduler.

#include "commands.hpp"
#include "options.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <fstream>
#include <memory>
#include <thread>

#include "caligo/emulator/dac_emulation.hpp"
#include "caligo/emulator/results.hpp"
#include "caligo/firmware/ether_dream_dac.hpp"
#include "caligo/firmware/field_clock.hpp"
#include "caligo/firmware/projector_firmware.hpp"
#include "caligo/firmware/projector_server.hpp"
#include "caligo/firmware/usb_device.hpp"
#include "caligo/host/ether_dream_link.hpp"
#include "caligo/host/frame_loop.hpp"
#include "caligo/host/helios_link.hpp"
#include "caligo/host/link_factory.hpp"
#include "caligo/host/results.hpp"
#include "caligo/protocol/transport.hpp"
#include "caligo/protocol/usb_transport.hpp"
#include "caligo/raster/image_io.hpp"

namespace caligo::cli {
namespace {

// `projectord --usb-vid/--usb-pid`: the firmware behind a USB device emulated with umockdev, its
// fields at 60 Hz, until SIGINT/SIGTERM (or, with --once, until the host lets the device go).
void serve_usb(const std::string& vid, const std::string& pid, const std::string& device_file,
               const std::string& log_path, bool once, bool json) {
  if (vid.empty() || pid.empty()) throw UsageError("--usb-vid and --usb-pid go together");
  const protocol::UsbDeviceId id =
      parse_option("--usb-vid/--usb-pid", vid + ":" + pid, protocol::parse_usb_id);
  if (!firmware::EmulatedUsbProjector::available()) {
    throw UsageError(
        "--usb-vid: the emulated USB device needs umockdev: run 'umockdev-wrapper caligo "
        "projectord ...'");
  }
  const auto device = parse_option("--usb-vid", vid, [&](const std::string&) {
    return std::make_unique<firmware::EmulatedUsbProjector>(id.vendor, id.product);
  });
  if (!device_file.empty()) write_text(device_file, device->root_dir() + "\n", "--device-file");
  std::ofstream log = open_output("--log", log_path);
  firmware::serve_usb_projector(*device, stop_on_signals(), once,
                                firmware::log_projector_events(log));
  protocol::Status s;
  device->with_firmware([&](firmware::ProjectorFirmware& fw) { s = fw.status(); });
  Json out;
  out["usb"] = protocol::to_string(id);
  out["devnode"] = device->devnode();
  out["out_bytes"] = device->out_bytes();
  out["in_bytes"] = device->in_bytes();
  out.update(host::projector_status_result(s));
  print_result(out, json);
}

// A DAC's points as received, "x y r g b i" a line in its own units (--points-out).
template <class Point>
void write_point(void* file, const Point& p) {
  *static_cast<std::ofstream*>(file)
      << p.x << ' ' << p.y << ' ' << +p.r << ' ' << +p.g << ' ' << +p.b << ' ' << +p.i << '\n';
}

// --composite-out: the DAC emulated on the display's [dac], projector and first channel.
std::unique_ptr<emulator::DacComposite> dac_composite(const std::string& path,
                                                      const std::string& display_option) {
  if (path.empty()) return nullptr;
  const host::DisplaySetup display = load_display_setting(display_option);
  const std::vector<Channel> channels = raster::display_channels(display.profile, 1);
  const calligraphic::CalligraphicProjector& projector = require_projector_setting(display);
  return parse_option("--display", display_option, [&](const std::string&) {
    return std::make_unique<emulator::DacComposite>(display.dac_or_default(), projector,
                                                    channels.front());
  });
}

void finish_dac_composite(const emulator::DacComposite* c, const std::string& path, Json& out) {
  if (c != nullptr)
    out.update(
        parse_option("--composite-out", path, [&](const std::string& p) { return c->write(p); }));
}

// `projectord --helios`: a Helios laser DAC behind a USB device emulated with umockdev, its frames
// played on the wall clock, until SIGINT/SIGTERM (or, with --once, until the host lets it go).
void serve_helios(const std::string& name, const std::string& device_file,
                  const std::string& points_out, std::uint64_t unplug_after,
                  emulator::DacComposite* composite, const std::string& composite_out, bool once,
                  bool json) {
  if (!firmware::EmulatedHeliosDac::available()) {
    throw UsageError(
        "--helios: the emulated USB device needs umockdev: run 'umockdev-wrapper caligo "
        "projectord ...'");
  }
  const auto device = parse_option("--helios", name, [](const std::string& n) {
    return std::make_unique<firmware::EmulatedHeliosDac>(n);
  });
  if (!device_file.empty())
    write_text(device_file, device->device().root_dir() + "\n", "--device-file");
  std::ofstream points = open_output("--points-out", points_out);
  if (points) {
    device->with_dac([&](firmware::HeliosDac& dac) {
      dac.observe_received(write_point<protocol::helios::Point>, &points);
    });
  }
  if (unplug_after > 0) device->device().unplug_after(unplug_after);
  firmware::serve_helios(*device, stop_on_signals(), once,
                         composite ? emulator::DacComposite::played_helios : nullptr, composite);
  Json out;
  out["devnode"] = device->device().devnode();
  device->with_dac([&](firmware::HeliosDac& dac) { out.update(emulator::helios_dac_result(dac)); });
  out["out_bytes"] = device->device().out_bytes();
  finish_dac_composite(composite, composite_out, out);
  print_result(out, json);
}

// `projectord --etherdream`: an Ether Dream DAC behind the TCP listener (docs/ether-dream.md).
// Each host gets the DAC's greeting, then its commands are answered as they come while the DAC's
// clock plays the buffer at the point rate on the wall clock. A host that goes (or is closed)
// stops the DAC, as the real one does.
struct EtherDreamServer {
  firmware::EtherDreamDac dac;
  firmware::EtherDreamFaults faults;
  emulator::DacComposite* composite = nullptr;
  const std::atomic<bool>* stop = nullptr;
  static std::string serve(void* self, protocol::StreamTransport& link) {
    auto& s = *static_cast<EtherDreamServer*>(self);
    if (s.composite != nullptr) s.composite->restart();  // each host's stream counts from its start
    return firmware::serve_ether_dream(
        link, s.dac, *s.stop, s.faults,
        s.composite ? emulator::DacComposite::played_ether_dream : nullptr, s.composite);
  }
};

// `projectord` over TCP: the firmware, its state kept across hosts.
struct ProjectorServer {
  firmware::ProjectorFirmware fw;
  firmware::ProjectorServeFaults faults;
  firmware::ProjectorServeCounts counts;
  firmware::ProjectorServeEvents events;
  const std::atomic<bool>* stop = nullptr;
  static std::string serve(void* self, protocol::StreamTransport& link) {
    auto& s = *static_cast<ProjectorServer*>(self);
    return firmware::serve_projector(link, s.fw, *s.stop, s.faults, s.counts, s.events);
  }
};

struct ProjectordArgs {
  std::string listen = "127.0.0.1:7700";
  bool allow_remote = false;
  bool once = false;
  std::string port_file, log;
  std::string usb_vid, usb_pid, device_file;
  int drop_every = 0;
  int max_version = protocol::kMaxVersion;
  bool ether_dream = false;
  bool helios = false;
  std::string helios_name = "caligo Helios";
  std::uint64_t unplug_after_bytes = 0;
  std::string composite_out;
  std::string display = "default";
  std::string points_out;
  firmware::EtherDreamFaults faults;
  bool json = false;
};

void projectord_command(const ProjectordArgs& args) {
  if (!args.composite_out.empty() && !args.ether_dream && !args.helios) {
    throw UsageError("--composite-out goes with --etherdream or --helios");
  }
  if (!args.points_out.empty() && !args.ether_dream && !args.helios) {
    throw UsageError("--points-out goes with --etherdream or --helios");
  }
  if (args.unplug_after_bytes != 0 && !args.helios) {
    throw UsageError("--unplug-after-bytes goes with --helios");
  }
  if (args.helios) {
    if (args.ether_dream || !args.usb_vid.empty() || args.drop_every != 0 ||
        args.max_version != protocol::kMaxVersion) {
      throw UsageError(
          "--helios takes none of --etherdream, --usb-vid, --drop-every, --max-version");
    }
    const auto composite = dac_composite(args.composite_out, args.display);
    serve_helios(args.helios_name, args.device_file, args.points_out, args.unplug_after_bytes,
                 composite.get(), args.composite_out, args.once, args.json);
    return;
  }
  if (!args.ether_dream &&
      (args.faults.emergency_stop_after_points != 0 || args.faults.silent_after_commands != 0)) {
    throw UsageError("--estop-after-points and --silent-after-commands go with --etherdream");
  }
  if (args.ether_dream && (!args.usb_vid.empty() || args.drop_every != 0 ||
                           args.max_version != protocol::kMaxVersion)) {
    throw UsageError("--etherdream takes none of --usb-vid, --drop-every, --max-version");
  }
  if (!args.usb_vid.empty() || !args.usb_pid.empty()) {
    if (args.max_version != protocol::kMaxVersion) {
      throw UsageError("--max-version: the emulated USB device speaks every version");
    }
    serve_usb(args.usb_vid, args.usb_pid, args.device_file, args.log, args.once, args.json);
    return;
  }
  // (Plain variables, not a structured binding: clang 14 cannot capture those in a lambda.)
  const host::HostPort where = parse_option("--listen", args.listen, host::parse_host_port);
  const std::string host = where.host;
  const int port = where.port;
  if (host != "127.0.0.1" && !args.allow_remote) {
    throw UsageError("--listen: " + host + " is not loopback; add --allow-remote to serve it");
  }
  protocol::StreamListener listener =
      parse_option("--listen", args.listen,
                   [&](const std::string&) { return protocol::StreamListener::tcp(host, port); });
  if (!args.port_file.empty()) {
    write_text(args.port_file, std::to_string(listener.port()) + "\n", "--port-file");
  }
  std::ofstream log = open_output("--log", args.log);
  const std::atomic<bool>& stop = stop_on_signals();
  Json out;
  out["port"] = listener.port();
  if (args.ether_dream) {
    std::ofstream points = open_output("--points-out", args.points_out);
    const auto composite = dac_composite(args.composite_out, args.display);
    EtherDreamServer server{firmware::EtherDreamDac(), args.faults, composite.get(), &stop};
    if (points) server.dac.observe_received(write_point<protocol::ether_dream::Point>, &points);
    out["hosts"] = firmware::serve_hosts(listener, stop, args.once, EtherDreamServer::serve,
                                         &server, firmware::log_host_events(log));
    out.update(emulator::ether_dream_dac_result(server.dac));
    finish_dac_composite(composite.get(), args.composite_out, out);
    print_result(out, args.json);
    return;
  }
  firmware::FirmwareConfig config;
  config.max_version = static_cast<std::uint8_t>(args.max_version);
  ProjectorServer server{
      firmware::ProjectorFirmware(config), {}, {}, firmware::log_projector_events(log), &stop};
  server.faults.drop_every = static_cast<std::uint32_t>(args.drop_every);
  out["hosts"] = firmware::serve_hosts(listener, stop, args.once, ProjectorServer::serve, &server,
                                       firmware::log_host_events(log));
  out["frames_dropped"] = server.counts.frames_dropped;
  out["max_version"] = args.max_version;
  out["fields_in_colour"] = server.counts.fields_in_colour;
  out.update(host::projector_status_result(server.fw.status()));
  print_result(out, args.json);
}

}  // namespace

void add_projectord_command(CLI::App& app) {
  auto args = std::make_shared<ProjectordArgs>();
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
  cmd->add_option(
      "--device-file", args->device_file,
      "with --usb-vid or --helios: write the emulated device's UMOCKDEV_DIR to this file");
  cmd->add_option("--drop-every", args->drop_every,
                  "a lossy link, for tests: drop every Nth frame received (0: none)")
      ->check(CLI::Range(0, 1000000));
  cmd->add_option("--max-version", args->max_version,
                  "the newest protocol version it speaks: 2 draws each point's colour, 1 is "
                  "firmware from before colour (every point white; protocol/SPEC.md)")
      ->capture_default_str()
      ->check(CLI::Range(1, static_cast<int>(protocol::kMaxVersion)));
  cmd->add_flag("--etherdream", args->ether_dream,
                "be an Ether Dream laser DAC on the TCP listener instead (its protocol, "
                "docs/ether-dream.md; the DAC's port is 7765)");
  cmd->add_flag("--helios", args->helios,
                "be a Helios laser DAC on an emulated USB device instead (1209:e500, "
                "docs/helios.md); needs umockdev-wrapper");
  cmd->add_option("--helios-name", args->helios_name, "with --helios: the DAC's name")
      ->capture_default_str();
  cmd->add_option("--unplug-after-bytes", args->unplug_after_bytes,
                  "with --helios, a fault for tests: the device is pulled out in the frame that "
                  "carries this bulk OUT byte");
  cmd->add_option("--points-out", args->points_out,
                  "with --etherdream or --helios: write every point received, x y r g b i a line "
                  "(the DAC's own units)");
  cmd->add_option("--estop-after-points", args->faults.emergency_stop_after_points,
                  "with --etherdream, a fault for tests: the light engine trips to emergency stop "
                  "after this many points played");
  cmd->add_option("--silent-after-commands", args->faults.silent_after_commands,
                  "with --etherdream, a fault for tests: the DAC answers nothing after this many "
                  "commands");
  cmd->add_option("--composite-out", args->composite_out,
                  "with --etherdream or --helios: at exit, write the last whole field the DAC "
                  "played as the beam emulator composites it (OpenEXR, cd/m2 at the eye)");
  cmd->add_option("--display", args->display,
                  "with --composite-out: the display file whose [dac], [calligraphic] and raster "
                  "geometry the DAC is emulated with, or 'default'")
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "print the summary at exit as JSON");
  cmd->callback([args] { projectord_command(*args); });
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
      "drive one projector from a fixed eye: each frame's calligraphic field of one channel, "
      "committed for the projector's next field, paced by its field clock (caligo run drives "
      "every channel along a timeline)");
  args->conditions.add(*cmd);
  cmd->add_option("--projector", args->projector,
                  "tcp://HOST:PORT or usb://VVVV:PPPP (caligo's protocol), or "
                  "etherdream://HOST[:PORT] (an Ether Dream laser DAC) or helios://[NAME] (a "
                  "Helios laser DAC on USB), each with the display's [dac] model")
      ->required();
  cmd->add_option("--display", args->display, "display file or 'default' (as calligraphic)")
      ->capture_default_str();
  cmd->add_option("--frames", args->frames, "fields to send")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--channel", args->channel, "channel index (default: the centre one)");
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->callback([args] {
    PipelineSetup setup = args->conditions.resolve();
    const host::DisplaySetup display = load_display_setting(args->display);
    const auto host = make_pipeline_host(setup, display.profile, require_projector_setting(display),
                                         args->conditions.channels);
    const int ch = args->channel < 0 ? static_cast<int>(setup.channels.size()) / 2 : args->channel;
    if (ch >= static_cast<int>(setup.channels.size())) {
      throw UsageError("--channel: there are " + std::to_string(setup.channels.size()) +
                       " channels (0.." + std::to_string(setup.channels.size() - 1) + ")");
    }
    std::unique_ptr<host::FieldLink> link =
        std::move(open_projector_setting({args->projector}, 1, display).front());
    host::SendSummary sent;
    try {
      sent = host::send_from_fixed_eye(*host, setup.scene, *setup.threshold, setup.inputs,
                                       setup.eye, link, static_cast<std::size_t>(ch), args->frames);
    } catch (const host::LinkError& e) {
      throw UsageError(e.what());
    }
    const host::LoopSummary& summary = sent.loop;
    Json out;
    out["projector"] = args->projector;
    out["points_per_list"] = sent.points_per_list;
    out.update(host::link_stats_result(summary.links[static_cast<std::size_t>(ch)]));
    out["elapsed_s"] = summary.elapsed_s;
    host::add_device_counts(out, *link);
    const std::optional<std::string> failure = link->failure();
    out["failure"] = failure ? Json(*failure) : Json();
    out["conditions"] = conditions_result(setup);
    print_result(out, args->json);
    // The projector's link failed during the run (the DAC stopped, went silent, the cable was
    // pulled): said, and the command fails.
    for (const std::string& e : summary.link_errors)
      std::fprintf(stderr, "caligo send: %s\n", e.c_str());
    if (failure) throw CheckFailed();
  });
}

}  // namespace caligo::cli
