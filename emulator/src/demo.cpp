#include "caligo/emulator/demo.hpp"

#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "caligo/calligraphic/ilda.hpp"
#include "caligo/emulator/frame_files.hpp"
#include "caligo/emulator/report.hpp"
#include "caligo/emulator/results.hpp"
#include "caligo/emulator/verifier.hpp"
#include "caligo/setup/frame_attributes.hpp"

namespace caligo::emulator {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A quantity as a setting's text with its unit, read back to the same double ("%.17g").
std::string with_unit(double value, const char* unit) {
  char text[48];
  std::snprintf(text, sizeof text, "%.17g%s", value, unit);
  return text;
}

// The mixed mode's calligraphic fields, one ILDA frame a channel.
void write_mixed_fields(const EmulatedFrame& mixed, const std::string& path) {
  std::vector<calligraphic::IldaFrame> ilda;
  for (std::size_t k = 0; k < mixed.channels.size(); ++k) {
    ilda.push_back(calligraphic::field_to_ilda(
        mixed.channels[k].field, "ch " + std::to_string(k + 1), static_cast<std::uint16_t>(k),
        static_cast<std::uint16_t>(mixed.channels.size())));
  }
  try {
    calligraphic::write_ilda(path, ilda);
  } catch (const calligraphic::IldaError& e) {
    throw setup::setting_error("--out", e.what());
  }
}

// One case's frames in every mode, each written (the mixed one's composite too).
std::vector<EmulatedFrame> emulate_and_write(const HybridEmulator& emu,
                                             const setup::PipelineSetup& p,
                                             const std::string& base) {
  std::vector<EmulatedFrame> frames;
  for (const DrawMode m : kDrawModes) {
    frames.push_back(emu.emulate(p.conditions, p.eye, m));
    const std::string name = base + "-" + std::string(to_string(m));
    try {
      write_emulated_frame(frames.back(), emu.display(),
                           setup::exr_condition_attributes(p, emu.display()),
                           m == DrawMode::mixed ? name + ".exr" : "", name + ".png");
    } catch (const raster::ImageError& e) {
      throw setup::setting_error("--out", e.what());
    }
  }
  return frames;
}

}  // namespace

std::string DemoCase::label() const {
  return std::string(category.name) + " by " + lighting.name;
}

std::string DemoCase::slug() const {
  std::string s = std::string(category.name) + "-" + lighting.name;
  for (char& ch : s) ch = ch == ' ' ? '-' : static_cast<char>(std::tolower(ch));
  return s;
}

std::vector<DemoCase> demo_cases() {
  std::vector<DemoCase> cases;
  for (const ApproachCategory& c : kApproachCategories) {
    const std::string name = c.name;
    if (name != "CAT I" && name != "CAT II" && name != "CAT IIIa") continue;
    cases.push_back({c, kNight});
    cases.push_back({c, kDay});
  }
  return cases;
}

DemoRun run_demo(const DemoOptions& o, const std::function<void(const DemoProgress&)>& progress) {
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec) throw setup::setting_error("--out", "cannot create " + o.out + ": " + ec.message());
  const auto start = std::chrono::steady_clock::now();
  const std::vector<DemoCase> cases = demo_cases();
  // Every case's setup is kept: the emulator refers to the first one's threshold model.
  std::vector<std::unique_ptr<setup::PipelineSetup>> setups;
  std::unique_ptr<HybridEmulator> emu;
  ReportCurves curves;
  ReportInput report;
  Result rows = Result::array();
  bool all_pass = true;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const DemoCase& c = cases[i];
    if (progress) progress({i, cases.size(), &c, false, false, 0.0});
    const auto t0 = std::chrono::steady_clock::now();
    setup::ConditionSettings s = o.base;
    s.rvr = with_unit(c.category.minimum_rvr_ft, "ft");
    s.background = with_unit(c.lighting.background.value(), "cd/m2");
    s.eye_distance = "0m";
    setups.push_back(std::make_unique<setup::PipelineSetup>(s.resolve()));
    setup::PipelineSetup& p = *setups.back();
    if (!emu) {
      p.channels = raster::display_channels(o.display.profile, s.channels);
      try {
        emu = std::make_unique<HybridEmulator>(p.scene, p.channels, o.display.profile,
                                               o.display.require_projector(), *p.threshold);
      } catch (const host::DisplaySetupError& e) {
        throw setup::setting_error("--display", e.what());
      }
      curves = report_curves(*p.threshold);
      report = report_input(p.scene.name, *p.threshold, *emu, curves);
      report.title = "caligo demo: what the pilot sees at CAT I, II and IIIa";
    }
    const std::string base = o.out + "/" + c.slug();
    const std::vector<EmulatedFrame> frames = emulate_and_write(*emu, p, base);
    write_mixed_fields(frames[2], base + "-mixed.ild");
    const Verification v = verify_frames(frames, emu->threshold(), p.conditions);
    all_pass = all_pass && v.pass;
    report.cases.push_back(
        {c.label(), v, p.conditions.background.value(), p.conditions.extinction.sigma.value()});
    if (progress) progress({i, cases.size(), &c, true, v.pass, seconds_since(t0)});
    Result row = verification_result(v);
    row["case"] = c.label();
    row["rvr_set_ft"] = c.category.minimum_rvr_ft;
    row["background_cd_m2"] = p.conditions.background.value();
    const std::string slug = c.slug();
    row["files"] = {slug + "-raster.png", slug + "-calligraphic.png", slug + "-mixed.png",
                    slug + "-split.png",  slug + "-mixed.exr",        slug + "-mixed.ild"};
    rows.push_back(row);
  }
  setup::write_setting_file("--out", o.out + "/report.html", html_report(report));
  Result summary;
  summary["cases"] = rows;
  summary["pass"] = all_pass;
  summary["out"] = o.out;
  summary["report"] = o.out + "/report.html";
  summary["seconds"] = seconds_since(start);
  setup::write_setting_file("--out", o.out + "/summary.json", summary.dump(2) + "\n");
  return {summary, report.scene, report.display};
}

namespace {

// printf into a string.
template <class... A>
void appendf(std::string& out, const char* format, A... a) {
  char line[256];
  std::snprintf(line, sizeof line, format, a...);
  out += line;
}

}  // namespace

std::string demo_table_text(const DemoRun& run, double seconds) {
  constexpr double kFt = 0.3048;
  std::string t;
  appendf(t, "\ncaligo demo: %s, eye on the runway (5 m up, at the aiming point)\n",
          run.scene.c_str());
  appendf(t, "display: %s\n\n", run.display.c_str());
  appendf(t, "%-18s %-9s %-37s %-21s %-12s %s\n", "case", "RVR set", "RVR seen on the display",
          "lights raster / beam", "energy diff", "result");
  appendf(t, "%-18s %-9s %-37s %-21s %-12s\n", "", "", "raster / calligraphic / mixed / split",
          "mixed; split", "(max)");
  for (const Result& r : run.summary["cases"]) {
    const Result& m = r["modes"];
    const auto seen_ft = [&](const char* mode) {
      return m[mode]["rvr_seen_m"].get<double>() / kFt;
    };
    char seen[80], lights[48], err[24];
    std::snprintf(seen, sizeof seen, "%.0f / %.0f / %.0f / %.0f ft", seen_ft("raster"),
                  seen_ft("calligraphic"), seen_ft("mixed"), seen_ft("split"));
    std::snprintf(lights, sizeof lights, "%d / %d; %d / %d", m["mixed"]["raster_lights"].get<int>(),
                  m["mixed"]["calligraphic_lights"].get<int>(),
                  m["split"]["raster_lights"].get<int>(),
                  m["split"]["calligraphic_lights"].get<int>());
    std::snprintf(err, sizeof err, "%.2f %%",
                  100.0 * std::max({r["max_energy_error"].get<double>(),
                                    r["mixed_max_energy_error"].get<double>(),
                                    r["split_max_energy_error"].get<double>()}));
    appendf(t, "%-18s %-9s %-37s %-21s %-12s %s\n", r["case"].get<std::string>().c_str(),
            (std::to_string(static_cast<int>(r["rvr_set_ft"].get<double>())) + " ft").c_str(), seen,
            lights, err, r["pass"].get<bool>() ? "pass" : "FAIL");
  }
  t += "\nRVR seen: the farthest runway edge light the verifier measures at or above threshold on "
       "the emulated display (one edge-light spacing is 60 m = 197 ft).\n";
  appendf(t,
          "files: %s/ (PNG previews, OpenEXR composites, ILDA fields, report.html, "
          "summary.json); %.1f s\n",
          run.summary["out"].get<std::string>().c_str(), seconds);
  return t;
}

}  // namespace caligo::emulator
