// `caligo qtg vgs` and `caligo qtg features`: the FAA Part 60 visual tests on the emulated
// display (emulator/qtg.hpp, docs/qtg.md).
#include "qtg_command.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "caligo/core/approach.hpp"
#include "caligo/emulator/qtg.hpp"
#include "caligo/emulator/qtg_matrix.hpp"
#include "caligo/emulator/report.hpp"
#include "caligo/raster/display.hpp"
#include "condition_args.hpp"
#include "display_command.hpp"
#include "emulate_commands.hpp"

namespace caligo::cli {
namespace {

AircraftGeometry aircraft_from_option(const std::string& path) {
  if (path.empty()) return AircraftGeometry{};
  try {
    return load_aircraft(path);
  } catch (const AircraftError& e) {
    throw UsageError(std::string("--aircraft: ") + e.what());
  }
}

// The emulated display with `channel` as its only channel.
std::unique_ptr<emulator::HybridEmulator> emulator_on(const PipelineSetup& setup,
                                                      const host::DisplaySetup& display,
                                                      const Channel& channel) {
  return std::make_unique<emulator::HybridEmulator>(setup.scene, std::vector<Channel>{channel},
                                                    display.profile, projector_of(display),
                                                    *setup.threshold);
}

Json vgs_json(const emulator::VgsResult& r) {
  Json out;
  out["vgs_near_m"] = r.segment.near_ahead_m;
  out["vgs_far_m"] = r.segment.far_ahead_m;
  out["vgs_length_m"] = r.segment.length_m();
  out["vgs_near_from_threshold_m"] = r.segment.near_along_m;
  out["vgs_far_from_threshold_m"] = r.segment.far_along_m;
  out["far_slant_m"] = r.segment.far_slant_m;
  out["far_law"] = std::string(to_string(r.segment.far_law));
  out["far_tolerance_m"] = r.far_tolerance_m;
  out["lights_in_segment"] = r.lights_in_segment;
  out["computed_visible_in_segment"] = r.computed_visible_in_segment;
  const ApproachPosition& p = r.position;
  out["position"] = {{"wheel_height_m", p.wheel_height_m},
                     {"eye_height_m", p.eye_height_m},
                     {"antenna_height_m", p.antenna_height_m},
                     {"eye_from_threshold_m", p.eye_along_m},
                     {"antenna_from_threshold_m", p.antenna_along_m},
                     {"glide_path_deg", p.glide_path_deg},
                     {"cutoff_depression_deg", p.cutoff_depression_deg}};
  Json modes = Json::object();
  for (const emulator::VgsModeResult& m : r.modes) {
    modes[std::string(emulator::to_string(m.mode))] = {
        {"lights_seen_in_segment", m.lights_seen_in_segment},
        {"near_end_lights", m.near_end_lights},
        {"near_end_seen", m.near_end_seen},
        {"far_end_seen_m", m.far_end_seen_m},
        {"near_pass", m.near_pass},
        {"far_pass", m.far_pass},
        {"pass", m.pass}};
  }
  out["modes"] = modes;
  Json lights = Json::array();
  for (const emulator::VgsLight& l : r.lights) {
    Json seen = Json::object();
    for (std::size_t k = 0; k < emulator::kQtgModeCount; ++k) {
      seen[std::string(emulator::to_string(emulator::kQtgModes[k]))] = l.seen[k];
    }
    lights.push_back({{"id", l.id},
                      {"kind", std::string(to_string(l.kind))},
                      {"ahead_m", l.ahead_m},
                      {"lateral_m", l.lateral_m},
                      {"visibility", l.visibility},
                      {"in_segment", l.in_segment},
                      {"computed_visible", l.computed_visible},
                      {"seen", seen}});
  }
  out["lights"] = lights;
  out["pass"] = r.pass;
  return out;
}

Json features_json(const std::vector<emulator::FeatureResult>& results) {
  Json items = Json::array();
  bool all = true;
  for (const emulator::FeatureResult& f : results) {
    Json modes = Json::object();
    for (const emulator::FeatureModeResult& m : f.modes) {
      modes[std::string(emulator::to_string(m.mode))] = {{"seen", m.seen},
                                                         {"pass", f.applicable && m.seen},
                                                         {"lights_seen", m.lights_seen},
                                                         {"groups_seen", m.groups_seen},
                                                         {"best_visibility", m.best_visibility}};
    }
    Json kinds = Json::array();
    for (const LightKind k : f.item.kinds) kinds.push_back(std::string(to_string(k)));
    items.push_back({{"item", f.item.item},
                     {"description", f.item.description},
                     {"distance_m", f.item.distance_m},
                     {"kinds", kinds},
                     {"lights_in_scene", f.lights_in_scene},
                     {"applicable", f.applicable},
                     {"eye_height_m", f.eye.up_m},
                     {"modes", modes},
                     {"pass", f.applicable ? Json(f.pass) : Json(nullptr)}});
    if (f.applicable) all = all && f.pass;
  }
  Json out;
  out["items"] = items;
  out["pass"] = all;
  return out;
}

// One VGS case: its JSON (without the per-light list when `lights` is false) and the report.
struct CaseResult {
  Json json;
  bool pass = false;
};

CaseResult vgs_case(const ConditionArgs& conditions, const std::string& aircraft_option,
                    const std::string& height_option, const std::string& display_option,
                    const std::string& report, bool lights) {
  PipelineSetup setup = conditions.resolve();
  const AircraftGeometry aircraft = aircraft_from_option(aircraft_option);
  const Metres height = parse_option("--height", height_option, parse_length);
  ApproachPosition position;
  try {
    position = approach_position(setup.scene.runway_ends.at(setup.conditions.runway_end), aircraft,
                                 height);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--height: ") + e.what());
  }
  const host::DisplaySetup display = display_setup_from_option(display_option);
  const Channel channel =
      emulator::cockpit_channel(raster::display_channels(display.profile, 1).front(), aircraft);
  const auto emu = emulator_on(setup, display, channel);
  const emulator::VgsResult r =
      emulator::run_vgs(*emu, setup.scene, setup.conditions, position, setup.inputs.instrument);
  Json out = vgs_json(r);
  if (!lights) out.erase("lights");
  out["aircraft"] = aircraft.name;
  setup.eye = position.eye;
  if (!report.empty()) {
    write_text(report, emulator::vgs_report_html(r, "caligo qtg vgs: " + aircraft.name),
               "--report");
    out["report"] = report;
  }
  out["conditions"] = conditions_json(setup);
  return {out, r.pass};
}

// One feature-recognition case, and its results for the text table.
CaseResult features_case(const ConditionArgs& conditions, const std::string& visibility_option,
                         const std::string& display_option,
                         std::vector<emulator::FeatureResult>* results_out = nullptr) {
  PipelineSetup setup = conditions.resolve();
  // As the MOR (the RVR instrument's view of it), or in flight mode as the flight visibility.
  const Metres visibility = parse_option("--visibility", visibility_option, parse_length);
  if (setup.inputs.visibility_mode == VisibilityMode::flight) {
    setup.inputs.rvr = visibility;
  } else {
    setup.inputs.mor = visibility;
  }
  setup.conditions = setup::resolve_conditions_setting(setup.scene, *setup.threshold, setup.inputs);
  const host::DisplaySetup display = display_setup_from_option(display_option);
  const auto emu =
      emulator_on(setup, display, raster::display_channels(display.profile, 1).front());
  std::vector<emulator::FeatureResult> results =
      emulator::run_features(*emu, setup.scene, setup.conditions, emulator::part60_feature_items());
  Json out = features_json(results);
  out["visibility_m"] = visibility.value();
  out["visibility_as"] = setup.inputs.mor ? "mor" : "flight";
  out["conditions"] = conditions_json(setup);
  const bool pass = out["pass"].get<bool>();
  if (results_out != nullptr) *results_out = std::move(results);
  return {out, pass};
}

// --matrix, --shard, --out: the matrix's cases of this shard as JSON lines (docs/qtg.md).
struct MatrixArgs {
  std::string matrix, shard = "1/1", out;
  void add(CLI::App& cmd) {
    cmd.add_option("--matrix", matrix,
                   "run a test matrix (TOML, docs/qtg.md): one JSON line per case; the axes "
                   "replace --scene, --display, --rvr/--visibility, --background/--time, --height "
                   "and --visibility-mode");
    cmd.add_option("--shard", shard, "with --matrix: run shard I of N (I/N, 1-based)")
        ->capture_default_str();
    cmd.add_option("--out", out, "with --matrix: write the JSON lines here (default: stdout)");
  }
};

// Runs `run(case, conditions)` for this shard's cases; exit 1 when a case failed.
template <class Run>
void run_matrix(const MatrixArgs& m, const std::string& test, const ConditionArgs& base,
                Run&& run) {
  emulator::QtgMatrix matrix;
  try {
    matrix = emulator::load_qtg_matrix(m.matrix);
  } catch (const emulator::QtgMatrixError& e) {
    throw UsageError(std::string("--matrix: ") + e.what());
  }
  if (matrix.test != test) {
    throw UsageError("--matrix: " + m.matrix + " is a '" + matrix.test + "' matrix; run it with " +
                     "caligo qtg " + matrix.test);
  }
  emulator::Shard shard;
  try {
    shard = emulator::parse_shard(m.shard);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--shard: ") + e.what());
  }
  std::ofstream file;
  if (!m.out.empty()) {
    file.open(m.out, std::ios::binary | std::ios::trunc);
    if (!file) throw UsageError("--out: cannot write " + m.out);
  }
  std::ostream& lines = m.out.empty() ? std::cout : file;
  char fingerprint[17];
  std::snprintf(fingerprint, sizeof fingerprint, "%016llx",
                static_cast<unsigned long long>(matrix.fingerprint));
  const std::vector<std::size_t> cases = emulator::shard_cases(matrix.size(), shard);
  bool all = true;
  std::size_t done = 0;
  for (const std::size_t k : cases) {
    const emulator::QtgCase c = matrix.at(k);
    ConditionArgs a = base;
    a.scene = c.scene_file;
    a.background = c.background;
    a.sky.time = c.time;
    a.visibility_mode = c.visibility_mode;
    Json parameters = {{"scene", c.scene},
                       {"display", c.display},
                       {test == "vgs" ? "rvr" : "visibility", c.setting},
                       {"visibility_mode", c.visibility_mode}};
    if (!c.background.empty()) parameters["background"] = c.background;
    if (!c.time.empty()) parameters["time"] = c.time;
    if (test == "vgs") parameters["height"] = c.height;
    CaseResult r;
    try {
      r = run(c, a);
    } catch (const UsageError& e) {
      throw UsageError("--matrix: case " + std::to_string(k) + " (" + parameters.dump() +
                       "): " + e.what());
    }
    all = all && r.pass;
    Json line = {{"case", k},     {"cases", matrix.size()},   {"matrix", fingerprint},
                 {"test", test},  {"parameters", parameters}, {"result", r.json},
                 {"pass", r.pass}};
    lines << line.dump() << '\n';
    lines.flush();
    std::fprintf(stderr, "caligo qtg %s: case %zu of %zu (%zu/%zu of shard %zu/%zu): %s\n",
                 test.c_str(), k + 1, matrix.size(), ++done, cases.size(), shard.index, shard.count,
                 r.pass ? "pass" : "FAIL");
  }
  if (!lines) throw UsageError("--out: writing " + (m.out.empty() ? "stdout" : m.out) + " failed");
  if (!all) throw CheckFailed();
}

void add_vgs(CLI::App& qtg) {
  struct Args {
    ConditionArgs conditions;
    std::string aircraft, height = "100ft", display = "default", report;
    MatrixArgs matrix;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = qtg.add_subcommand(
      "vgs",
      "the visual ground segment (Part 60 App. A, Table A2A): computed from the aircraft on the "
      "glide slope and the model world, and what the emulated display shows of it in each "
      "drawing mode; exit 1 when a mode fails the tolerance");
  args->conditions.add(*cmd);
  cmd->add_option("--aircraft", args->aircraft,
                  "aircraft geometry (TOML, docs/aircraft-format.md; default: a representative "
                  "narrow-body)");
  cmd->add_option("--height", args->height, "main-wheel height above the runway (m, ft)")
      ->capture_default_str();
  cmd->add_option("--display", args->display, "display file or 'default' (as emulate)")
      ->capture_default_str();
  cmd->add_option("--report", args->report,
                  "write the side view (eye, cut-off line, glide slope, segment, lights seen) as "
                  "a self-contained HTML page");
  args->matrix.add(*cmd);
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->callback([args] {
    if (!args->matrix.matrix.empty()) {
      if (!args->report.empty()) throw UsageError("--report: with --matrix use caligo qtg merge");
      run_matrix(args->matrix, "vgs", args->conditions,
                 [&](const emulator::QtgCase& c, ConditionArgs& a) {
                   a.rvr = c.setting;
                   return vgs_case(a, args->aircraft, c.height, c.display_file, "", false);
                 });
      return;
    }
    const CaseResult r =
        vgs_case(args->conditions, args->aircraft, args->height, args->display, args->report, true);
    if (args->json) {
      print_result(r.json, true);
    } else {
      // The table a QTG page shows; every value in the JSON.
      Json brief = r.json;
      brief.erase("lights");
      print_result(brief, false);
    }
    if (!r.pass) throw CheckFailed();
  });
}

void add_features(CLI::App& qtg) {
  struct Args {
    ConditionArgs conditions;
    std::string visibility = "5sm", display = "default";
    MatrixArgs matrix;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = qtg.add_subcommand(
      "features",
      "visual feature recognition (Part 60 App. A, Table A3C item 2): each item's lights from its "
      "distance on the extended 3 deg glide slope, in each drawing mode; exit 1 when an item "
      "fails");
  args->conditions.add(*cmd);
  cmd->add_option("--visibility", args->visibility,
                  "the visibility the conditions recreate (m, km, ft, sm, nm; replaces --rvr): "
                  "the meteorological optical range, or with --visibility-mode flight the flight "
                  "visibility")
      ->capture_default_str();
  cmd->add_option("--display", args->display, "display file or 'default' (as emulate)")
      ->capture_default_str();
  args->matrix.add(*cmd);
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->callback([args] {
    if (!args->matrix.matrix.empty()) {
      run_matrix(args->matrix, "features", args->conditions,
                 [&](const emulator::QtgCase& c, ConditionArgs& a) {
                   return features_case(a, c.setting, c.display_file);
                 });
      return;
    }
    std::vector<emulator::FeatureResult> results;
    const CaseResult r = features_case(args->conditions, args->visibility, args->display, &results);
    if (args->json) {
      print_result(r.json, true);
    } else {
      // One row an item: its distance, seen or not in each mode.
      std::printf("%-5s %10s  %-14s %-14s %-14s %s\n", "item", "distance", "raster", "calligraphic",
                  "mixed", "result");
      for (const emulator::FeatureResult& f : results) {
        const auto cell = [&](std::size_t k) {
          return !f.applicable ? "-" : (f.modes[k].seen ? "seen" : "NOT SEEN");
        };
        std::printf("%-5s %8.0f m  %-14s %-14s %-14s %s  %s\n", f.item.item.c_str(),
                    f.item.distance_m, cell(0), cell(1), cell(2),
                    !f.applicable ? "n/a" : (f.pass ? "pass" : "FAIL"), f.item.description.c_str());
      }
      std::printf("visibility %.0f m (%s), RVR read %.0f m: %s\n",
                  r.json["visibility_m"].get<double>(),
                  r.json["visibility_as"] == "mor" ? "MOR" : "flight visibility",
                  r.json["conditions"]["rvr_m"].get<double>(), r.pass ? "pass" : "FAIL");
    }
    if (!r.pass) throw CheckFailed();
  });
}

// The lines of the shards, checked: one matrix, every case once.
std::vector<Json> read_shards(const std::vector<std::string>& files) {
  std::vector<Json> lines;
  for (const std::string& path : files) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw UsageError("merge: cannot read " + path);
    std::string text;
    for (int n = 1; std::getline(in, text); ++n) {
      if (text.empty()) continue;
      const std::string where = path + ":" + std::to_string(n);
      Json j;
      try {
        j = Json::parse(text);
      } catch (const Json::parse_error& e) {
        throw UsageError("merge: " + where + ": not a JSON line (" + e.what() + ")");
      }
      for (const char* key : {"case", "cases", "matrix", "test", "parameters", "result", "pass"}) {
        if (!j.is_object() || !j.contains(key)) {
          throw UsageError("merge: " + where + ": not a caligo qtg line (no '" + key + "')");
        }
      }
      if (!j["case"].is_number_unsigned() || !j["cases"].is_number_unsigned() ||
          !j["matrix"].is_string() || !j["pass"].is_boolean() || !j["test"].is_string()) {
        throw UsageError("merge: " + where + ": a key of the wrong type");
      }
      if (!lines.empty() &&
          (j["matrix"] != lines.front()["matrix"] || j["cases"] != lines.front()["cases"])) {
        throw UsageError("merge: " + where + ": from another matrix (" +
                         j["matrix"].get<std::string>() + ", not " +
                         lines.front()["matrix"].get<std::string>() + ")");
      }
      lines.push_back(std::move(j));
    }
  }
  if (lines.empty()) throw UsageError("merge: no lines in the files given");
  std::sort(lines.begin(), lines.end(), [](const Json& a, const Json& b) {
    return a["case"].get<std::size_t>() < b["case"].get<std::size_t>();
  });
  const std::size_t cases = lines.front()["cases"].get<std::size_t>();
  std::vector<std::size_t> missing;
  std::size_t next = 0;
  for (const Json& j : lines) {
    const std::size_t k = j["case"].get<std::size_t>();
    if (k < next) throw UsageError("merge: case " + std::to_string(k) + " appears twice");
    if (k >= cases) throw UsageError("merge: case " + std::to_string(k) + " past the matrix's end");
    for (; next < k; ++next) missing.push_back(next);
    next = k + 1;
  }
  for (; next < cases; ++next) missing.push_back(next);
  if (!missing.empty()) {
    std::string list;
    for (std::size_t i = 0; i < missing.size() && i < 10; ++i) {
      list += (i ? ", " : "") + std::to_string(missing[i]);
    }
    throw UsageError("merge: " + std::to_string(missing.size()) + " of " + std::to_string(cases) +
                     " cases missing (" + list + (missing.size() > 10 ? ", ..." : "") +
                     "): a shard not run or not given");
  }
  return lines;
}

std::string merge_report_html(const std::vector<Json>& lines) {
  const std::string test = lines.front()["test"].get<std::string>();
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  std::size_t passed = 0;
  for (const Json& j : lines) passed += j["pass"].get<bool>() ? 1 : 0;
  s << "<!doctype html><html><head><meta charset=\"utf-8\"><title>caligo qtg " << test
    << " matrix</title><style>body{font-family:sans-serif;margin:2em}table{border-collapse:"
       "collapse}td,th{border:1px solid #999;padding:2px 6px}.fail{background:#fdd}</style>"
       "</head><body><h1>caligo qtg "
    << test << ": " << lines.size() << " cases</h1>\n<p>Matrix "
    << lines.front()["matrix"].get<std::string>() << "; " << passed << " pass, "
    << lines.size() - passed << " fail.</p>\n<table><tr><th>case</th><th>parameters</th>";
  if (test == "vgs") {
    s << "<th>VGS near (m)</th><th>VGS far (m)</th>";
  } else {
    s << "<th>items passed</th>";
  }
  for (const char* mode : {"raster", "calligraphic", "mixed"}) s << "<th>" << mode << "</th>";
  s << "<th>result</th></tr>\n";
  for (const Json& j : lines) {
    const Json& r = j["result"];
    const bool pass = j["pass"].get<bool>();
    std::string parameters;
    for (const auto& [key, value] : j["parameters"].items()) {
      parameters += (parameters.empty() ? "" : ", ") + key + " " + value.get<std::string>();
    }
    s << "<tr" << (pass ? "" : " class=\"fail\"") << "><td>" << j["case"].get<std::size_t>()
      << "</td><td>" << emulator::html_escape(parameters) << "</td>";
    std::array<bool, 3> modes{true, true, true};
    if (test == "vgs") {
      s << "<td>" << r.value("vgs_near_m", 0.0) << "</td><td>" << r.value("vgs_far_m", 0.0)
        << "</td>";
      int k = 0;
      for (const char* mode : {"raster", "calligraphic", "mixed"}) {
        modes[static_cast<std::size_t>(k++)] = r["modes"][mode]["pass"].get<bool>();
      }
    } else {
      int applicable = 0, ok = 0;
      for (const Json& item : r["items"]) {
        if (!item["applicable"].get<bool>()) continue;
        ++applicable;
        ok += item["pass"].get<bool>() ? 1 : 0;
        int k = 0;
        for (const char* mode : {"raster", "calligraphic", "mixed"}) {
          bool& m = modes[static_cast<std::size_t>(k++)];
          m = m && item["modes"][mode]["pass"].get<bool>();
        }
      }
      s << "<td>" << ok << " / " << applicable << "</td>";
    }
    for (const bool m : modes) s << "<td>" << (m ? "pass" : "FAIL") << "</td>";
    s << "<td>" << (pass ? "pass" : "FAIL") << "</td></tr>\n";
  }
  s << "</table></body></html>\n";
  return s.str();
}

void add_merge(CLI::App& qtg) {
  struct Args {
    std::vector<std::string> files;
    std::string report, out;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = qtg.add_subcommand(
      "merge",
      "join the JSON lines of a matrix's shards (caligo qtg vgs|features --matrix --shard): "
      "every case once, in order; the summary, the merged lines and the report; exit 1 when a "
      "case failed");
  cmd->add_option("files", args->files, "the shards' JSON-lines files")->required();
  cmd->add_option("--report", args->report, "write the matrix's report as an HTML page");
  cmd->add_option("--out", args->out, "write the merged lines, in case order");
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->callback([args] {
    const std::vector<Json> lines = read_shards(args->files);
    std::size_t passed = 0;
    std::string merged;
    for (const Json& j : lines) {
      passed += j["pass"].get<bool>() ? 1 : 0;
      merged += j.dump() + "\n";
    }
    if (!args->out.empty()) write_text(args->out, merged, "--out");
    if (!args->report.empty()) write_text(args->report, merge_report_html(lines), "--report");
    Json out = {{"test", lines.front()["test"]},   {"matrix", lines.front()["matrix"]},
                {"cases", lines.size()},           {"passed", passed},
                {"failed", lines.size() - passed}, {"pass", passed == lines.size()}};
    if (!args->report.empty()) out["report"] = args->report;
    if (!args->out.empty()) out["out"] = args->out;
    print_result(out, args->json);
    if (passed != lines.size()) throw CheckFailed();
  });
}

}  // namespace

void add_qtg_command(CLI::App& app) {
  auto* qtg = app.add_subcommand(
      "qtg",
      "the FAA Part 60 visual tests a qualification test guide holds, on the emulated display");
  qtg->require_subcommand(1);
  add_vgs(*qtg);
  add_features(*qtg);
  add_merge(*qtg);
}

}  // namespace caligo::cli
