// `caligo emulate`, `caligo check` and `caligo demo`: the emulated hybrid display and its verifier.
#include "emulate_commands.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "caligo/calligraphic/ilda.hpp"
#include "caligo/emulator/emulator.hpp"
#include "caligo/emulator/report.hpp"
#include "caligo/emulator/results.hpp"
#include "caligo/emulator/verifier.hpp"
#include "caligo/raster/dither.hpp"
#include "caligo/raster/image_io.hpp"
#include "condition_args.hpp"
#include "display_command.hpp"
#include "render_command.hpp"

namespace caligo::cli {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::unique_ptr<emulator::HybridEmulator> make_emulator(PipelineSetup& setup,
                                                        const std::string& display_option,
                                                        int channel_count) {
  const host::DisplaySetup display = display_setup_from_option(display_option);
  setup.channels = raster::display_channels(display.profile, channel_count);
  return std::make_unique<emulator::HybridEmulator>(setup.scene, setup.channels, display.profile,
                                                    projector_of(display), *setup.threshold);
}

// Channels side by side in one row-major image.
template <class F>
std::vector<float> side_by_side(const emulator::EmulatedFrame& f, F&& pixels) {
  const int w = f.channels.front().composite.width(), h = f.channels.front().composite.height();
  const auto n = static_cast<int>(f.channels.size());
  std::vector<float> out(static_cast<std::size_t>(w) * n * h);
  for (int k = 0; k < n; ++k) {
    blit<float>(pixels(f.channels[static_cast<std::size_t>(k)]), w, h, out, w * n, k * w);
  }
  return out;
}

// The preview: the composite through the display's own inverse EOTF, each channel clamped at its
// peak (the beam's spots, far above the raster peak, show white), channels side by side.
std::vector<std::uint8_t> preview_of(const emulator::EmulatedFrame& f,
                                     const raster::DisplayProfile& display) {
  const int w = f.channels.front().composite.width(), h = f.channels.front().composite.height();
  const auto n = static_cast<int>(f.channels.size());
  std::vector<std::uint8_t> out(3 * static_cast<std::size_t>(w) * n * h);
  for (int k = 0; k < n; ++k) {
    blit<std::uint8_t>(
        raster::preview_rgb8(f.channels[static_cast<std::size_t>(k)].composite, display), 3 * w, h,
        out, 3 * w * n, 3 * k * w);
  }
  return out;
}

void write_emulation(const emulator::EmulatedFrame& f, const PipelineSetup& setup,
                     const raster::DisplayProfile& display, const std::string& exr,
                     const std::string& png) {
  const int w = f.channels.front().composite.width() * static_cast<int>(f.channels.size());
  const int h = f.channels.front().composite.height();
  try {
    if (!exr.empty()) {
      const std::vector<float> composite = side_by_side(
          f, [](const emulator::ChannelEmulation& c) { return c.composite.luminance(); });
      const std::vector<float> dark =
          side_by_side(f, [](const emulator::ChannelEmulation& c) { return c.dark.luminance(); });
      std::vector<float> x(composite.size()), z(composite.size());
      for (std::size_t k = 0; k < f.channels.size(); ++k) {
        const raster::HdrFrame& c = f.channels[k].composite;
        std::vector<float> cx(c.luminance().size()), cz(c.luminance().size());
        c.tristimulus_xz(cx, cz);
        blit<float>(cx, c.width(), c.height(), x, w, static_cast<int>(k) * c.width());
        blit<float>(cz, c.width(), c.height(), z, w, static_cast<int>(k) * c.width());
      }
      const raster::ExrLayer layers[] = {
          {"composite.X", x}, {"composite.Y", composite}, {"composite.Z", z}, {"dark.Y", dark}};
      std::vector<raster::ExrNamedAttribute> attrs = exr_condition_attributes(setup, display);
      attrs.push_back({"caligo.mode", std::string(emulator::to_string(f.mode))});
      attrs.push_back({"caligo.channels", static_cast<double>(f.channels.size())});
      raster::write_exr(exr, w, h, layers, attrs);
    }
    if (!png.empty()) raster::write_png_rgb8(png, w, h, preview_of(f, display));
  } catch (const raster::ImageError& e) {
    throw UsageError(e.what());
  }
}

std::vector<std::pair<std::string, std::unique_ptr<ThresholdModel>>> report_curves(
    const PipelineSetup& setup) {
  std::vector<std::pair<std::string, std::unique_ptr<ThresholdModel>>> c;
  c.emplace_back("FAA", std::make_unique<FaaThreshold>());
  c.emplace_back("ICAO", std::make_unique<IcaoThreshold>());
  c.emplace_back("Blackwell (F = 1)", std::make_unique<BlackwellThreshold>());
  if (const auto* custom = dynamic_cast<const CustomThreshold*>(setup.threshold.get())) {
    c.emplace_back("custom: " + custom->label(), std::make_unique<CustomThreshold>(*custom));
  }
  return c;
}

emulator::ReportInput report_input(
    const PipelineSetup& setup, const emulator::HybridEmulator& emu,
    const std::vector<std::pair<std::string, std::unique_ptr<ThresholdModel>>>& curves) {
  emulator::ReportInput r;
  r.scene = setup.scene.name;
  r.display = emu.display().name + " + " + emu.projector().name;
  r.gamuts.emplace_back("raster display", emu.display().primaries);
  if (emu.projector().primaries) r.gamuts.emplace_back("beam", *emu.projector().primaries);
  r.threshold_model = std::string(setup.threshold->name());
  for (const auto& [label, model] : curves) r.thresholds.emplace_back(label, model.get());
  return r;
}

}  // namespace

void write_text(const std::string& path, const std::string& text, const std::string& what) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  f.close();
  if (!f) throw UsageError(what + ": cannot write " + path);
}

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
    const auto t0 = std::chrono::steady_clock::now();
    write_emulation(f, setup, emu->display(), args->exr, args->png);
    Json out = emulator::emulation_result(f);
    if (args->json) out["lights"] = emulator::drawn_lights_result(f, *setup.threshold);
    out["width"] = emu->display().width_px * static_cast<int>(f.channels.size());
    out["height"] = emu->display().height_px;
    out["exr"] = args->exr;
    if (!args->png.empty()) out["png"] = args->png;
    out["stage_s"]["write"] = seconds_since(t0);
    out["conditions"] = conditions_json(setup);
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
      Json modes = Json::object();
      for (const emulator::ModeVerification& m : v.modes) {
        modes[std::string(emulator::to_string(m.mode))] = emulator::measurements_result(m);
      }
      write_text(args->dump_lights, modes.dump(1) + "\n", "--dump-lights");
    }
    if (!args->report.empty()) {
      const auto curves = report_curves(setup);
      emulator::ReportInput r = report_input(setup, *emu, curves);
      r.title = "caligo check";
      r.cases.push_back(
          {"RVR " + std::to_string(static_cast<int>(std::lround(setup.conditions.rvr.value()))) +
               " m",
           v, setup.conditions.background.value(), setup.conditions.extinction.sigma.value()});
      write_text(args->report, emulator::html_report(r), "--report");
    }
    Json out = emulator::verification_result(v);
    if (args->json) {  // every light drawn in each mode, as intended and as measured
      for (const emulator::ModeVerification& m : v.modes) {
        out["modes"][std::string(emulator::to_string(m.mode))]["lights"] =
            emulator::measurements_result(m);
      }
    }
    if (!args->report.empty()) out["report"] = args->report;
    out["conditions"] = conditions_json(setup);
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
    struct Case {
      const char* category;
      const char* rvr;
      double rvr_ft;
      const char* light;
      const char* background;
    };
    // The US minima (FAA Order 8400.13 / AC 120-28): CAT I 1800 ft, CAT II 1200 ft, CAT IIIa
    // 700 ft; night: a dark horizon (1e-3 cd/m²); day: an overcast horizon of 1000 cd/m².
    const Case cases[] = {{"CAT I", "1800ft", 1800, "night", "0.001cd/m2"},
                          {"CAT I", "1800ft", 1800, "day", "1000cd/m2"},
                          {"CAT II", "1200ft", 1200, "night", "0.001cd/m2"},
                          {"CAT II", "1200ft", 1200, "day", "1000cd/m2"},
                          {"CAT IIIa", "700ft", 700, "night", "0.001cd/m2"},
                          {"CAT IIIa", "700ft", 700, "day", "1000cd/m2"}};
    std::error_code ec;
    std::filesystem::create_directories(args->out, ec);
    if (ec) throw UsageError("--out: cannot create " + args->out + ": " + ec.message());
    const auto start = std::chrono::steady_clock::now();
    std::vector<std::unique_ptr<PipelineSetup>> setups;
    std::unique_ptr<emulator::HybridEmulator> emu;
    std::vector<std::pair<std::string, std::unique_ptr<ThresholdModel>>> curves;
    emulator::ReportInput report;
    Json rows = Json::array();
    bool all_pass = true;
    const int n = static_cast<int>(std::size(cases));
    for (int i = 0; i < n; ++i) {
      const Case& c = cases[i];
      std::string slug = std::string(c.category) + "-" + c.light;
      for (char& ch : slug) ch = ch == ' ' ? '-' : static_cast<char>(std::tolower(ch));
      std::fprintf(stderr, "caligo demo: [%d/%d] %s by %s, RVR %s ...", i + 1, n, c.category,
                   c.light, c.rvr);
      std::fflush(stderr);
      const auto t0 = std::chrono::steady_clock::now();
      // The case as the pipeline commands' own options would give it.
      setup::ConditionSettings ca;
      ca.rvr = c.rvr;
      ca.background = c.background;
      ca.eye_distance = "0m";
      ca.threshold.model = args->threshold;
      ca.threshold.calibration = args->calibration;
      ca.light_overrides = args->light_overrides;
      // Every case's setup is kept: the emulator refers to the first one's threshold model.
      setups.push_back(std::make_unique<PipelineSetup>(ca.resolve()));
      PipelineSetup& setup = *setups.back();
      if (!emu) {
        emu = make_emulator(setup, args->display, ca.channels);
        curves = report_curves(setup);
        report = report_input(setup, *emu, curves);
        report.title = "caligo demo: what the pilot sees at CAT I, II and IIIa";
      }
      // The three modes, each written, then verified.
      emulator::Verification v;
      v.rvr_set_m = setup.conditions.rvr.value();
      std::vector<emulator::EmulatedFrame> frames;
      for (const emulator::DrawMode m : emulator::kDrawModes) {
        frames.push_back(emu->emulate(setup.conditions, setup.eye, m));
        const std::string base = args->out + "/" + slug + "-" + std::string(emulator::to_string(m));
        write_emulation(frames.back(), setup, emu->display(),
                        m == emulator::DrawMode::mixed ? base + ".exr" : "", base + ".png");
      }
      // The mixed mode's calligraphic fields, one ILDA frame a channel.
      std::vector<calligraphic::IldaFrame> ilda;
      const emulator::EmulatedFrame& mixed = frames[2];
      for (std::size_t k = 0; k < mixed.channels.size(); ++k) {
        ilda.push_back(calligraphic::field_to_ilda(
            mixed.channels[k].field, "ch " + std::to_string(k + 1), static_cast<std::uint16_t>(k),
            static_cast<std::uint16_t>(mixed.channels.size())));
      }
      try {
        calligraphic::write_ilda(args->out + "/" + slug + "-mixed.ild", ilda);
      } catch (const calligraphic::IldaError& e) {
        throw UsageError(std::string("--out: ") + e.what());
      }
      v = emulator::verify_frames(frames, emu->threshold(), setup.conditions);
      all_pass = all_pass && v.pass;
      report.cases.push_back({std::string(c.category) + " by " + c.light, v,
                              setup.conditions.background.value(),
                              setup.conditions.extinction.sigma.value()});
      const double s = seconds_since(t0);
      std::fprintf(stderr, " %s (%.1f s)\n", v.pass ? "pass" : "FAIL", s);
      Json row = emulator::verification_result(v);
      row["case"] = std::string(c.category) + " by " + c.light;
      row["rvr_set_ft"] = c.rvr_ft;
      row["background_cd_m2"] = setup.conditions.background.value();
      row["files"] = {slug + "-raster.png", slug + "-calligraphic.png", slug + "-mixed.png",
                      slug + "-split.png",  slug + "-mixed.exr",        slug + "-mixed.ild"};
      rows.push_back(row);
    }
    write_text(args->out + "/report.html", emulator::html_report(report), "--out");
    Json summary;
    summary["cases"] = rows;
    summary["pass"] = all_pass;
    summary["out"] = args->out;
    summary["report"] = args->out + "/report.html";
    summary["seconds"] = seconds_since(start);
    write_text(args->out + "/summary.json", summary.dump(2) + "\n", "--out");
    if (args->json) {
      std::cout << summary.dump(2) << "\n";
    } else {
      constexpr double kFt = 0.3048;
      std::printf("\ncaligo demo: %s, eye on the runway (5 m up, at the aiming point)\n",
                  report.scene.c_str());
      std::printf("display: %s\n\n", report.display.c_str());
      std::printf("%-18s %-9s %-37s %-21s %-12s %s\n", "case", "RVR set", "RVR seen on the display",
                  "lights raster / beam", "energy diff", "result");
      std::printf("%-18s %-9s %-37s %-21s %-12s\n", "", "", "raster / calligraphic / mixed / split",
                  "mixed; split", "(max)");
      for (const Json& r : rows) {
        const Json& m = r["modes"];
        char seen[80], lights[48], err[24];
        std::snprintf(seen, sizeof seen, "%.0f / %.0f / %.0f / %.0f ft",
                      m["raster"]["rvr_seen_m"].get<double>() / kFt,
                      m["calligraphic"]["rvr_seen_m"].get<double>() / kFt,
                      m["mixed"]["rvr_seen_m"].get<double>() / kFt,
                      m["split"]["rvr_seen_m"].get<double>() / kFt);
        std::snprintf(
            lights, sizeof lights, "%d / %d; %d / %d", m["mixed"]["raster_lights"].get<int>(),
            m["mixed"]["calligraphic_lights"].get<int>(), m["split"]["raster_lights"].get<int>(),
            m["split"]["calligraphic_lights"].get<int>());
        std::snprintf(err, sizeof err, "%.2f %%",
                      100.0 * std::max({r["max_energy_error"].get<double>(),
                                        r["mixed_max_energy_error"].get<double>(),
                                        r["split_max_energy_error"].get<double>()}));
        std::printf(
            "%-18s %-9s %-37s %-21s %-12s %s\n", r["case"].get<std::string>().c_str(),
            (std::to_string(static_cast<int>(r["rvr_set_ft"].get<double>())) + " ft").c_str(), seen,
            lights, err, r["pass"].get<bool>() ? "pass" : "FAIL");
      }
      std::printf(
          "\nRVR seen: the farthest runway edge light the verifier measures at or above "
          "threshold on the emulated display (one edge-light spacing is 60 m = 197 ft).\n");
      std::printf(
          "files: %s/ (PNG previews, OpenEXR composites, ILDA fields, report.html, "
          "summary.json); %.1f s\n",
          args->out.c_str(), seconds_since(start));
    }
    if (!all_pass) throw CheckFailed();
  });
}

}  // namespace caligo::cli
