// `caligo ig` (caligo as a CIGI 3.3 image generator, host/image_generator.hpp) and
// `caligo cigi-host` (a small CIGI host, host/cigi_host.hpp): options, progress, logs, summaries.

#include "commands.hpp"
#include "options.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>

#include "caligo/core/time.hpp"
#include "caligo/host/cigi_host.hpp"
#include "caligo/host/image_generator.hpp"
#include "caligo/host/results.hpp"
#include "caligo/setup/run_settings.hpp"

namespace caligo::cli {
namespace {

std::uint32_t address_option(const std::string& option, const std::string& text,
                             bool allow_remote) {
  std::uint32_t a = 0;
  try {
    a = protocol::parse_ipv4(text);
  } catch (const std::invalid_argument& e) {
    throw UsageError(option + ": " + e.what());
  }
  if (!protocol::is_loopback(a) && !allow_remote) {
    throw UsageError(option + ": " + text + " is not loopback; add --allow-remote to serve it");
  }
  return a;
}

namespace {

struct IgArgs {
  ConditionArgs conditions;
  std::string display = "default";
  int cigi_port = 8004, host_port = 8005;
  std::string bind = "127.0.0.1";
  bool allow_remote = false;
  std::string sync = "host", rate = "60Hz", visibility_is = "rvr";
  int channel = 0;
  std::vector<std::string> projectors;
  long long frames = 0;
  std::string log, capture, port_file;
  bool log_light_ids = false, video = false, json = false;
};

void ig_command(const IgArgs& args) {
  if (!args.conditions.eye.empty() || !args.conditions.eye_distance.empty()) {
    throw UsageError("--eye: the host places the eye (the ownship, entity 0)");
  }
  PipelineSetup setup = args.conditions.resolve();
  const host::DisplaySetup display = load_display_setting(args.display);
  if (args.channel > args.conditions.channels) {
    throw UsageError("--channel: " + std::to_string(args.channel) + " of " +
                     std::to_string(args.conditions.channels) + " channels");
  }
  const auto hybrid = make_pipeline_host(setup, display.profile, display.projector,
                                         args.conditions.channels, {}, args.channel - 1);
  std::unique_ptr<host::HybridHost> raster_only;
  if (display.projector) {
    raster_only = std::make_unique<host::HybridHost>(setup.scene, setup.channels, display.profile,
                                                     std::nullopt, *setup.threshold);
  }
  const std::size_t channels = setup.channels.size();
  if (!args.projectors.empty() && !display.projector) {
    throw UsageError("--projector: the display " + args.display +
                     " has no [calligraphic] table to drive a projector with");
  }
  host::IgLoopOptions options;
  options.listen.address = address_option("--bind", args.bind, args.allow_remote);
  options.listen.port = static_cast<std::uint16_t>(args.cigi_port);
  options.host_port = static_cast<std::uint16_t>(args.host_port);
  options.sync = args.sync == "host" ? host::SyncMode::host : host::SyncMode::free;
  options.free_rate_hz = setup::read_rate_setting("--rate", args.rate);
  options.host_frames = args.frames;
  options.video = args.video;
  if (!args.capture.empty()) options.capture = args.capture;
  options.on_listening = [&](const protocol::UdpEndpoint& at) {
    std::fprintf(stderr, "caligo ig: CIGI on %s:%u, %s sync\n",
                 protocol::format_ipv4(at.address).c_str(), at.port, args.sync.c_str());
    if (!args.port_file.empty()) {
      std::ofstream f(args.port_file);
      f << at.port << "\n";
      if (!f) throw UsageError("--port-file: cannot write " + args.port_file);
    }
  };
  std::vector<std::unique_ptr<host::FieldLink>> links =
      open_projector_setting(args.projectors, channels, display);
  std::ofstream log = open_output("--log", args.log);
  host::IgSessionOptions session_options;
  session_options.visibility_is =
      args.visibility_is == "rvr" ? host::VisibilityMeaning::rvr : host::VisibilityMeaning::mor;
  host::IgSession session(setup.scene, *setup.threshold, setup.inputs, session_options);
  const std::atomic<bool>& stop = stop_on_signals();
  Stopwatch clock;
  const int first_channel = args.channel > 0 ? args.channel - 1 : 0;
  const auto on_frame = [&](const host::IgFrame& f) {
    if (log) {
      log << host::ig_frame_result(f, args.log_light_ids, first_channel + 1).dump() << "\n";
    }
    if (clock.progress_due()) {
      std::fprintf(stderr, "\rcaligo ig: host frame %u, %lld frames drawn   ", f.host_frame,
                   static_cast<long long>(f.loop.number + 1));
      std::fflush(stderr);
    }
  };
  host::IgSummary s;
  try {
    s = host::run_image_generator(*hybrid, raster_only.get(), session, links, options, stop,
                                  on_frame);
  } catch (const host::LinkError& e) {
    throw UsageError(std::string("--projector: ") + e.what());
  } catch (const std::runtime_error& e) {
    throw UsageError(std::string("--cigi-port: ") + e.what());
  }
  std::fprintf(stderr, "\n");
  for (const std::string& e : s.link_errors) std::fprintf(stderr, "caligo ig: %s\n", e.c_str());
  Json out = host::ig_result(s);
  const Json projectors =
      host::projector_results(links, s.links, args.projectors, first_channel + 1);
  out["projectors"] = projectors;
  out["link_errors"] = s.link_errors;
  out["interrupted"] = s.interrupted;
  out["elapsed_s"] = s.elapsed_s;
  out["channels_drawn"] = channels;
  print_result(out, args.json);
}

}  // namespace

void add_ig(CLI::App& app) {
  auto args = std::make_shared<IgArgs>();
  auto* cmd = app.add_subcommand(
      "ig",
      "caligo as a CIGI 3.3 image generator: a simulator host sends the ownship, the time and "
      "the visibility; each host frame is answered with a Start of Frame and drawn on the "
      "projectors (docs/cigi.md)");
  args->conditions.add(*cmd);
  cmd->add_option("--display", args->display, "display file (docs/display-format.md) or 'default'")
      ->capture_default_str();
  cmd->add_option("--cigi-port", args->cigi_port, "UDP port the host's messages come to (0: any)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--host-port", args->host_port,
                  "UDP port of the host that Start of Frame goes to (0: the port it sent from)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--bind", args->bind, "IPv4 address to receive on")->capture_default_str();
  cmd->add_flag("--allow-remote", args->allow_remote,
                "receive on an address other than loopback (127.0.0.0/8)");
  cmd->add_option("--sync", args->sync,
                  "host: one frame per IG Control received; free: frames at --rate with the "
                  "latest state")
      ->capture_default_str()
      ->check(CLI::IsMember({"host", "free"}));
  cmd->add_option("--rate", args->rate, "frame rate with --sync free (Hz)")->capture_default_str();
  cmd->add_option("--visibility-is", args->visibility_is,
                  "what the host's visibility range is: rvr (the instructor's RVR) or mor (a "
                  "meteorological visibility, the RVR then what the instrument reads in it)")
      ->capture_default_str()
      ->check(CLI::IsMember({"rvr", "mor"}));
  cmd->add_option("--channel", args->channel,
                  "draw only this channel (1..--channels) of the layout: one IG per channel")
      ->check(CLI::Range(1, 16));
  cmd->add_option("--projector", args->projectors,
                  "tcp://HOST:PORT or usb://VVVV:PPPP, one per channel drawn, in channel order");
  cmd->add_option("--frames", args->frames,
                  "exit after this many host frames (default: run "
                  "until interrupted)")
      ->check(CLI::Range(1LL, 100000000LL));
  cmd->add_option("--log", args->log,
                  "one JSON object per frame drawn (JSON Lines): caligo run's, with host_frame, "
                  "ig_frame, cigi_packets, cigi_bad");
  cmd->add_flag("--log-light-ids", args->log_light_ids,
                "with --log: the ids of the lights drawn, by path, in each line");
  cmd->add_option("--capture", args->capture,
                  "write every CIGI datagram in and out to this libpcap file (Wireshark)");
  cmd->add_option("--port-file", args->port_file, "write the CIGI port received on to this file");
  cmd->add_flag("--video", args->video, "render each frame's raster video too");
  cmd->add_flag("--json", args->json, "print the summary as JSON");
  cmd->callback([args] { ig_command(*args); });
}

namespace {

struct CigiHostArgs {
  SceneArgs scene;
  std::string runway;
  std::vector<std::string> to{"127.0.0.1:8004"};
  std::string listen = "127.0.0.1:8005";
  setup::TrajectorySettings path{"", "5km"};
  std::string visibility = "1200ft", time;
  int step = 0;
  std::string rate = "60Hz", pace = "realtime", byte_order = "big";
  long long frames = 0;
  std::string log;
  bool json = false;
};

void cigi_host_command(const CigiHostArgs& args) {
  const Scene scene = args.scene.load();
  if (scene.runway_ends.empty()) throw UsageError("--scene: the scene has no runway to fly to");
  std::size_t end = 0;
  if (!args.runway.empty()) {
    const std::optional<std::size_t> found = find_runway_end(scene, args.runway);
    if (!found) throw UsageError("--runway: the scene has no runway end '" + args.runway + "'");
    end = *found;
  }
  const host::Trajectory trajectory = args.path.resolve(&scene.runway_ends[end], "5km");
  host::CigiHostScript script;
  script.rate_hz = setup::read_rate_setting("--rate", args.rate);
  script.visibility_m = parse_option("--visibility", args.visibility, parse_length).value();
  if (!args.time.empty()) script.time = parse_option("--time", args.time, parse_iso8601);
  if (args.step > 0) script.light_step = args.step;
  script.order =
      args.byte_order == "big" ? protocol::cigi::ByteOrder::big : protocol::cigi::ByteOrder::little;
  host::CigiHostOptions options;
  options.to.clear();
  for (const std::string& t : args.to) {
    options.to.push_back(parse_option(
        "--to", t, [](const std::string& s) { return protocol::parse_udp_endpoint(s); }));
  }
  try {
    options.listen = protocol::parse_udp_endpoint(args.listen, true);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--listen: ") + e.what());
  }
  options.frames = args.frames;
  options.pace = args.pace == "sof" ? host::HostPace::start_of_frame : host::HostPace::realtime;
  std::ofstream log = open_output("--log", args.log);
  const geodesy::SceneFrame frame(scene.origin);
  const std::atomic<bool>& stop = stop_on_signals();
  Stopwatch clock;
  const auto on_frame = [&](const host::HostFrameSent& f) {
    if (log) log << host::host_frame_sent_result(f).dump() << "\n";
    if (clock.progress_due()) {
      std::fprintf(stderr, "\rcaligo cigi-host: host frame %u, %.1f s   ", f.host_frame, f.t_s);
      std::fflush(stderr);
    }
  };
  host::CigiHostSummary s;
  try {
    s = host::run_cigi_host(script, frame, trajectory, options, stop, on_frame);
  } catch (const std::runtime_error& e) {
    throw UsageError(std::string("--listen: ") + e.what());
  }
  std::fprintf(stderr, "\n");
  print_result(host::cigi_host_result(s), args.json);
}

}  // namespace

void add_cigi_host(CLI::App& app) {
  auto args = std::make_shared<CigiHostArgs>();
  auto* cmd = app.add_subcommand(
      "cigi-host",
      "a small CIGI 3.3 host: a straight-in approach sent as IG Control + Entity Control each "
      "frame, with the time and the visibility, to one or more IGs");
  cmd->add_option("--to", args->to, "HOST:PORT of an IG, once per IG")->capture_default_str();
  cmd->add_option("--listen", args->listen,
                  "HOST:PORT that Start of Frame comes back to (port 0: any)")
      ->capture_default_str();
  args->scene.add(*cmd, std::string(kSceneHelp) + ": the runway flown to");
  cmd->add_option("--runway", args->runway, "landing end (default: the scene's first)");
  cmd->add_option("--approach-from", args->path.approach_from,
                  "start this far before the threshold (m, km, ft, NM)")
      ->capture_default_str();
  cmd->add_option("--glide-slope", args->path.glide_slope, "glide slope (deg)")
      ->capture_default_str();
  cmd->add_option("--trajectory", args->path.trajectory,
                  "fly this eye instead of the approach (CSV t_s,east_m,north_m,up_m,"
                  "heading_deg,pitch_deg,roll_deg in the scene frame, docs/timeline.md)");
  cmd->add_option("--speed", args->path.speed, "ground speed (m/s, km/h, kt)")
      ->capture_default_str();
  cmd->add_option("--visibility", args->visibility,
                  "the visibility sent in Atmosphere Control (m, ft)")
      ->capture_default_str();
  cmd->add_option("--time", args->time,
                  "UTC date and time sent in Celestial Sphere Control (ISO 8601, e.g. "
                  "2026-12-13T22:00Z; default: none, the date marked not valid)");
  cmd->add_option("--step", args->step, "light step 1..5 of every circuit (default: not sent)")
      ->check(CLI::Range(1, 5));
  cmd->add_option("--rate", args->rate, "host frame rate (Hz)")->capture_default_str();
  cmd->add_option("--pace", args->pace,
                  "realtime: frames on the wall clock; sof: each frame once the IGs' Start of "
                  "Frame for the last has come (as fast as they draw)")
      ->capture_default_str()
      ->check(CLI::IsMember({"realtime", "sof"}));
  cmd->add_option("--byte-order", args->byte_order, "byte order sent: big or little")
      ->capture_default_str()
      ->check(CLI::IsMember({"big", "little"}));
  cmd->add_option("--frames", args->frames,
                  "host frames to send (default: the approach to its stop on the runway)")
      ->check(CLI::Range(1LL, 100000000LL));
  cmd->add_option("--log", args->log,
                  "one JSON object per host frame sent: host_frame, t_s, the eye meant in the "
                  "scene frame, the ownship sent (lat, lon, alt_m, yaw/pitch/roll)");
  cmd->add_flag("--json", args->json, "print the summary as JSON");
  cmd->callback([args] { cigi_host_command(*args); });
}

}  // namespace

void add_ig_commands(CLI::App& app) {
  add_ig(app);
  add_cigi_host(app);
}

}  // namespace caligo::cli
