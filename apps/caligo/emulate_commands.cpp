// `caligo emulate`, `caligo check` and `caligo demo`: the emulated hybrid display and its verifier.

#include "commands.hpp"
#include "options.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "caligo/calligraphic/ilda.hpp"
#include "caligo/emulator/demo.hpp"
#include "caligo/emulator/emulator.hpp"
#include "caligo/emulator/frame_files.hpp"
#include "caligo/emulator/report.hpp"
#include "caligo/emulator/results.hpp"
#include "caligo/emulator/verifier.hpp"
#include "caligo/raster/dither.hpp"
#include "caligo/raster/image_io.hpp"

namespace caligo::cli {
namespace {

std::unique_ptr<emulator::HybridEmulator> make_emulator(PipelineSetup& setup,
                                                        const std::string& display_option,
                                                        int channel_count) {
  const host::DisplaySetup display = load_display_setting(display_option);
  setup.channels = raster::display_channels(display.profile, channel_count);
  return std::make_unique<emulator::HybridEmulator>(setup.scene, setup.channels, display.profile,
                                                    require_projector_setting(display),
                                                    *setup.threshold);
}

void write_emulation(const emulator::EmulatedFrame& f, const PipelineSetup& setup,
                     const raster::DisplayProfile& display, const std::string& exr,
                     const std::string& png) {
  try {
    emulator::write_emulated_frame(f, display, exr_condition_attributes(setup, display), exr, png);
  } catch (const raster::ImageError& e) {
    throw UsageError(e.what());
  }
}

}  // namespace

void add_emulate_command(CLI::App& app) {
  struct Args {
    ConditionArgs conditions;
    std::string display = "default";
    std::string mode = "mixed";
    std::uint64_t frame = 0;
    std::string exr, png;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "emulate",
      "one frame of the hybrid display emulated: the raster video through the display's EOTF "
      "and the calligraphic beam the firmware sequences, composited in cd/m2");
  args->conditions.add(*cmd);
  cmd->add_option("--display", args->display,
                  "display file (docs/display-format.md, with its [calligraphic] table) or "
                  "'default'")
      ->capture_default_str();
  cmd->add_option("--mode", args->mode,
                  "raster, calligraphic, mixed (the hybrid as it runs) or split (odd ids held "
                  "to raster)")
      ->capture_default_str()
      ->check(CLI::IsMember({"raster", "calligraphic", "mixed", "split"}));
  cmd->add_option("--frame", args->frame, "frame number: the dither's first field")
      ->capture_default_str();
  cmd->add_option("--exr", args->exr,
                  "the composite and the lights-off display (OpenEXR, cd/m2, conditions in the "
                  "header)")
      ->required();
  cmd->add_option("--png", args->png, "a preview: the composite through the display's EOTF");
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->callback([args] {
    PipelineSetup setup = args->conditions.resolve();
    const auto emu = make_emulator(setup, args->display, args->conditions.channels);
    const emulator::EmulatedFrame f = emu->emulate(
        setup.conditions, setup.eye, emulator::parse_draw_mode(args->mode), args->frame);
    const Stopwatch writing;
    write_emulation(f, setup, emu->display(), args->exr, args->png);
    Json out = emulator::emulation_result(f);
    if (args->json) out["lights"] = emulator::drawn_lights_result(f, *setup.threshold);
    out["width"] = emu->display().width_px * static_cast<int>(f.channels.size());
    out["height"] = emu->display().height_px;
    out["exr"] = args->exr;
    if (!args->png.empty()) out["png"] = args->png;
    out["stage_s"]["write"] = writing.seconds();
    out["conditions"] = conditions_result(setup);
    print_result(out, args->json);
  });
}

void add_check_command(CLI::App& app) {
  struct Args {
    ConditionArgs conditions;
    std::string display = "default";
    std::string report, dump_lights;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "check",
      "the verifier: the same frame all-raster, all-calligraphic and mixed on the emulated "
      "display, measured light by light; exit 1 when a check fails");
  args->conditions.add(*cmd);
  cmd->add_option("--display", args->display, "display file or 'default' (as emulate)")
      ->capture_default_str();
  cmd->add_option("--report", args->report, "write the report as a self-contained HTML page");
  cmd->add_option("--dump-lights", args->dump_lights,
                  "write every light's measurement in every mode as JSON (docs/emulator.md)");
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->callback([args] {
    PipelineSetup setup = args->conditions.resolve();
    const auto emu = make_emulator(setup, args->display, args->conditions.channels);
    const emulator::Verification v = emulator::verify(*emu, setup.conditions, setup.eye);
    if (!args->dump_lights.empty()) {
      write_text(args->dump_lights, emulator::lights_by_mode_result(v.modes).dump(1) + "\n",
                 "--dump-lights");
    }
    if (!args->report.empty()) {
      write_text(args->report,
                 emulator::check_report_html(setup.scene.name, *setup.threshold, *emu, v,
                                             setup.conditions),
                 "--report");
    }
    Json out = emulator::verification_result(v);
    if (args->json) {  // every light drawn in each mode, as intended and as measured
      const Json by_mode = emulator::lights_by_mode_result(v.modes);
      for (const auto& [mode, lights] : by_mode.items()) out["modes"][mode]["lights"] = lights;
    }
    if (!args->report.empty()) out["report"] = args->report;
    out["conditions"] = conditions_result(setup);
    print_result(out, args->json);
    if (!v.pass) throw CheckFailed();
  });
}

void add_demo_command(CLI::App& app) {
  struct Args {
    std::string out = "caligo-demo";
    std::string display = "default";
    std::string threshold = "icao", calibration, light_overrides;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "demo",
      "the main job: the default airport on the default hybrid display, the eye on the runway, "
      "at CAT I, CAT II and CAT IIIa RVR by night and by day; writes images, ILDA fields and the "
      "report, and prints the verifier's table");
  cmd->add_option("--out", args->out, "folder for the images, ILDA files and report")
      ->capture_default_str();
  cmd->add_option("--display", args->display, "display file or 'default'")->capture_default_str();
  cmd->add_option("--threshold", args->threshold,
                  "visual threshold model of the instrument and the display: faa, icao, custom "
                  "(needs --calibration; its curve joins the report's plot) or blackwell")
      ->capture_default_str()
      ->check(CLI::IsMember({"faa", "icao", "custom", "blackwell"}));
  cmd->add_option("--calibration", args->calibration,
                  "TOML calibration of the custom threshold (docs/threshold-calibration.md)");
  cmd->add_option("--light-overrides", args->light_overrides,
                  "light properties refined over the scene's (TOML, docs/light-overrides.md)");
  cmd->add_flag("--json", args->json, "print the summary as JSON instead of the table");
  cmd->callback([args] {
    emulator::DemoOptions o;
    o.out = args->out;
    o.base.threshold.model = args->threshold;
    o.base.threshold.calibration = args->calibration;
    o.base.light_overrides = args->light_overrides;
    o.display = load_display_setting(args->display);
    const Stopwatch clock;
    const emulator::DemoRun run = emulator::run_demo(o, [](const emulator::DemoProgress& p) {
      if (!p.done) {
        std::fprintf(stderr, "caligo demo: [%zu/%zu] %s by %s, RVR %.0fft ...", p.index + 1,
                     p.count, p.c->category.name, p.c->lighting.name, p.c->category.minimum_rvr_ft);
        std::fflush(stderr);
      } else {
        std::fprintf(stderr, " %s (%.1f s)\n", p.pass ? "pass" : "FAIL", p.seconds);
      }
    });
    std::cout << (args->json ? run.summary.dump(2) + "\n"
                             : emulator::demo_table_text(run, clock.seconds()));
    if (!run.summary["pass"].get<bool>()) throw CheckFailed();
  });
}

}  // namespace caligo::cli
