// `caligo run`: the frame loop (host/frame_loop.hpp) from the command line: its eye, timeline and
// projectors from the options; each frame's video, log line and progress; the summary.

#include "commands.hpp"
#include "options.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "caligo/host/frame_images.hpp"
#include "caligo/host/frame_loop.hpp"
#include "caligo/host/results.hpp"
#include "caligo/raster/image_io.hpp"
#include "caligo/setup/run_settings.hpp"

namespace caligo::cli {
namespace {

struct RunArgs {
  ConditionArgs conditions;
  std::string display = "default";
  std::string timeline;
  setup::TrajectorySettings path;
  int frames = 0;
  std::string duration;
  std::string rate = "60Hz";
  bool realtime = false;
  std::vector<std::string> projectors;
  std::string video_dir, log;
  bool json = false;
};

// The eye over time: --trajectory's file, --approach-from's approach, or the fixed eye.
host::Trajectory trajectory_of(const RunArgs& args, const PipelineSetup& setup) {
  const bool fixed_eye = !args.conditions.eye.empty() || !args.conditions.eye_distance.empty();
  if (!args.path.trajectory.empty() && (fixed_eye || !args.path.approach_from.empty())) {
    throw UsageError(
        "--trajectory: give it alone, without --eye, --eye-distance or --approach-from");
  }
  if (fixed_eye && !args.path.approach_from.empty()) {
    throw UsageError("--approach-from: give it or --eye/--eye-distance, not both");
  }
  if (fixed_eye) return host::Trajectory::fixed(setup.eye);
  const auto& ends = setup.scene.runway_ends;
  return args.path.resolve(ends.empty() ? nullptr : &ends[setup.conditions.runway_end], "3km");
}

void run_command(const RunArgs& args) {
  PipelineSetup setup = args.conditions.resolve();
  const host::DisplaySetup display = load_display_setting(args.display);
  const auto host =
      make_pipeline_host(setup, display.profile, display.projector, args.conditions.channels);
  const std::size_t channels = setup.channels.size();
  if (!args.projectors.empty() && !display.projector) {
    throw UsageError("--projector: the display " + args.display +
                     " has no [calligraphic] table to drive a projector with");
  }
  const double rate_hz = setup::read_rate_setting("--rate", args.rate);

  const host::Trajectory trajectory = trajectory_of(args, setup);
  const host::ConditionTimeline timeline =
      args.timeline.empty()
          ? host::ConditionTimeline()
          : parse_option("--timeline", args.timeline, host::ConditionTimeline::load);
  const long long frames = setup::resolve_frame_count(args.frames, args.duration, rate_hz,
                                                      timeline.duration_s, trajectory.duration_s());

  // The projectors, one per channel in order.
  std::vector<std::unique_ptr<host::FieldLink>> links =
      open_projector_setting(args.projectors, channels, display);
  std::ofstream log = open_output("--log", args.log);
  if (!args.video_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(args.video_dir, ec);
    if (ec) throw UsageError("--video-dir: cannot create " + args.video_dir);
  }
  host::FrameLoopOptions options;
  options.rate_hz = rate_hz;
  options.frames = frames;
  options.realtime = args.realtime;
  options.video = !args.video_dir.empty();
  const std::atomic<bool>& stop = stop_on_signals();
  Stopwatch clock;
  // What each frame leaves: its video, its log line, the progress.
  const auto on_frame = [&](const host::LoopFrame& lf) {
    if (options.video) {
      parse_option("--video-dir", args.video_dir, [&](const std::string& dir) {
        return host::write_video_png(dir, lf.number, *lf.frame, display.profile);
      });
    }
    if (log) log << host::loop_frame_result(lf).dump() << "\n";
    const long long done = lf.number + 1;
    if (clock.progress_due(done == frames)) {
      const double elapsed = clock.seconds();
      std::fprintf(stderr, "\rcaligo run: frame %lld/%lld, %.1f frames/s   ", done, frames,
                   elapsed > 0.0 ? static_cast<double>(done) / elapsed : 0.0);
      std::fflush(stderr);
    }
  };
  host::LoopSummary summary;
  try {
    summary = host::run_frames(*host, setup.scene, *setup.threshold, setup.inputs, trajectory,
                               timeline, links, options, stop, on_frame);
  } catch (const std::domain_error& e) {
    throw UsageError(std::string("--timeline: ") + e.what());
  } catch (const host::LinkError& e) {
    throw UsageError(std::string("--projector: ") + e.what());
  }
  std::fprintf(stderr, "\n");
  for (const std::string& e : summary.link_errors) {
    std::fprintf(stderr, "caligo run: %s\n", e.c_str());
  }
  const Json projectors = host::projector_results(links, summary.links, args.projectors, 0);
  Json out = host::loop_result(summary, frames, rate_hz, channels);
  out["projectors"] = projectors;
  if (!args.log.empty()) out["log"] = args.log;
  out["conditions"] = conditions_result(setup);
  print_result(out, args.json);
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand(
      "run",
      "the frame loop: the eye on an approach (or a trajectory), the conditions of a timeline, "
      "each frame's hybrid fields sent to the projectors, one per channel");
  args->conditions.add(*cmd);
  cmd->add_option("--display", args->display, "display file (docs/display-format.md) or 'default'")
      ->capture_default_str();
  cmd->add_option("--timeline", args->timeline,
                  "conditions over time: RVR, background, light step (TOML, docs/timeline.md)");
  cmd->add_option("--trajectory", args->path.trajectory,
                  "the eye over time (CSV t_s,east_m,north_m,up_m,heading_deg,pitch_deg,roll_deg)");
  cmd->add_option("--approach-from", args->path.approach_from,
                  "a straight-in approach from this far before the threshold (m, km, ft; "
                  "default 3km when no --eye, --eye-distance or --trajectory is given)");
  cmd->add_option("--glide-slope", args->path.glide_slope, "the approach's glide slope (deg)")
      ->capture_default_str();
  cmd->add_option("--speed", args->path.speed, "the approach's ground speed (m/s, km/h, kt)")
      ->capture_default_str();
  cmd->add_option("--frames", args->frames, "frames to run (default: the timeline's length)")
      ->check(CLI::Range(1, 100000000));
  cmd->add_option("--duration", args->duration, "time to run (s, min), instead of --frames");
  cmd->add_option("--rate", args->rate, "frame rate (Hz)")->capture_default_str();
  cmd->add_flag("--realtime", args->realtime,
                "hold each frame to the frame rate's clock (default: as fast as the projectors "
                "draw, or as fast as possible without one)");
  cmd->add_option("--projector", args->projectors,
                  "tcp://HOST:PORT or usb://VVVV:PPPP, one per channel in channel order");
  cmd->add_option("--video-dir", args->video_dir,
                  "write each frame's video (every channel side by side) as PNG here");
  cmd->add_option("--log", args->log, "one JSON object per frame (JSON Lines)");
  cmd->add_flag("--json", args->json, "print the summary as JSON");
  cmd->callback([args] { run_command(*args); });
}

}  // namespace caligo::cli
