// `caligo schedule`: every light's visibility and display path for one frame.

#include "commands.hpp"
#include "options.hpp"

#include <fstream>
#include <memory>

#include "caligo/core/schedule_results.hpp"

namespace caligo::cli {
void add_schedule_command(CLI::App& app) {
  struct Args {
    ConditionArgs conditions;
    std::string dump;
    int threads = 1;
    double draw_ratio = 1.0;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "schedule",
      "one frame of the lightpoint scheduler: visibility and display path of every light");
  args->conditions.add(*cmd);
  cmd->add_option("--dump-lights", args->dump, "write every drawn light to this JSON file");
  cmd->add_option("--draw-visibility-ratio", args->draw_ratio,
                  "draw (and dump) lights down to this multiple of threshold: 1 the scheduler's "
                  "own cut-off, 0.25 what emulate and check draw")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 1.0));
  cmd->add_option("--threads", args->threads, "worker threads (the output does not depend on it)")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->callback([args] {
    PipelineSetup setup = args->conditions.resolve();
    // The host's schedule on the default hybrid display (its channels and projector budget).
    host::HostOptions options;
    options.scheduler_threads = args->threads;
    options.draw_visibility_ratio = args->draw_ratio;
    const auto host =
        make_pipeline_host(setup, raster::default_display(), calligraphic::default_projector(),
                           args->conditions.channels, options);
    const FrameSchedule frame = host->schedule(setup.conditions, setup.eye);
    Json out = schedule_result(frame, setup.channels, args->draw_ratio);
    out["conditions"] = conditions_result(setup);
    if (!args->dump.empty()) {
      std::ofstream file = open_output("--dump-lights", args->dump);
      file << scheduled_lights_result(frame).dump(1) << "\n";
      if (!file) throw UsageError("--dump-lights: write to " + args->dump + " failed");
      out["dump_lights"] = args->dump;
    }
    print_result(out, args->json);
  });
}

}  // namespace caligo::cli
