#include "caligo/emulator/qtg_run.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "caligo/core/approach.hpp"
#include "caligo/emulator/report.hpp"
#include "caligo/emulator/results.hpp"

namespace caligo::emulator {
namespace {

AircraftGeometry aircraft_setting(const std::string& path) {
  if (path.empty()) return AircraftGeometry{};
  try {
    return load_aircraft(path);
  } catch (const AircraftError& e) {
    throw setup::setting_error("--aircraft", e.what());
  }
}

// The emulated display with `channel` as its only channel.
std::unique_ptr<HybridEmulator> emulator_on(const setup::PipelineSetup& p,
                                            const host::DisplaySetup& display,
                                            const Channel& channel) {
  try {
    return std::make_unique<HybridEmulator>(p.scene, std::vector<Channel>{channel}, display.profile,
                                            display.require_projector(), *p.threshold);
  } catch (const host::DisplaySetupError& e) {
    throw setup::setting_error("--display", e.what());
  }
}

host::DisplaySetup display_setting(const std::string& path) {
  try {
    return host::load_display_setup(path);
  } catch (const host::DisplaySetupError& e) {
    throw setup::setting_error("--display", e.what());
  }
}

// The parameters a matrix's case sets, as its line names them.
Result case_parameters(const QtgMatrix& matrix, const QtgCase& c) {
  const bool vgs = matrix.test == "vgs";
  Result p = {{"scene", c.scene},
              {"display", c.display},
              {vgs ? "rvr" : "visibility", c.setting},
              {"visibility_mode", c.visibility_mode}};
  if (!c.background.empty()) p["background"] = c.background;
  if (!c.time.empty()) p["time"] = c.time;
  if (vgs) p["height"] = c.height;
  return p;
}

}  // namespace

QtgCaseResult run_vgs_case(const setup::ConditionSettings& settings,
                           const std::string& aircraft_file, const std::string& height,
                           const host::DisplaySetup& display, bool lights,
                           const std::string& report_path) {
  setup::PipelineSetup p = settings.resolve();
  const AircraftGeometry aircraft = aircraft_setting(aircraft_file);
  const Metres wheels = setup::read_setting("--height", height, parse_length);
  ApproachPosition position;
  try {
    position = approach_position(p.scene.runway_ends.at(p.conditions.runway_end), aircraft, wheels);
  } catch (const std::invalid_argument& e) {
    throw setup::setting_error("--height", e.what());
  }
  const Channel channel =
      cockpit_channel(raster::display_channels(display.profile, 1).front(), aircraft);
  const auto emu = emulator_on(p, display, channel);
  const VgsResult r = run_vgs(*emu, p.scene, p.conditions, position, p.inputs.instrument);
  QtgCaseResult out;
  out.result = vgs_result(r);
  if (!lights) out.result.erase("lights");
  out.result["aircraft"] = aircraft.name;
  p.eye = position.eye;
  if (!report_path.empty()) {
    out.report_html = vgs_report_html(r, "caligo qtg vgs: " + aircraft.name);
    out.result["report"] = report_path;
  }
  out.result["conditions"] = setup::conditions_result(p);
  out.pass = r.pass;
  return out;
}

QtgCaseResult run_features_case(const setup::ConditionSettings& settings,
                                const std::string& visibility, const host::DisplaySetup& display,
                                std::vector<FeatureResult>* items_out) {
  setup::PipelineSetup p = settings.resolve();
  // As the MOR (the RVR instrument's view of it), or in flight mode as the flight visibility.
  const Metres v = setup::read_setting("--visibility", visibility, parse_length);
  if (p.inputs.visibility_mode == VisibilityMode::flight) {
    p.inputs.rvr = v;
  } else {
    p.inputs.mor = v;
  }
  p.conditions = setup::resolve_conditions_setting(p.scene, *p.threshold, p.inputs);
  const auto emu = emulator_on(p, display, raster::display_channels(display.profile, 1).front());
  std::vector<FeatureResult> items =
      run_features(*emu, p.scene, p.conditions, part60_feature_items());
  QtgCaseResult out;
  out.result = features_result(items);
  out.result["visibility_m"] = v.value();
  out.result["visibility_as"] = p.inputs.mor ? "mor" : "flight";
  out.result["conditions"] = setup::conditions_result(p);
  out.pass = out.result["pass"].get<bool>();
  if (items_out != nullptr) *items_out = std::move(items);
  return out;
}

bool run_qtg_shard(const QtgMatrix& matrix, Shard shard, const setup::ConditionSettings& base,
                   const std::string& aircraft_file, std::ostream& lines,
                   const std::function<void(const QtgShardProgress&)>& progress) {
  char fingerprint[17];
  std::snprintf(fingerprint, sizeof fingerprint, "%016llx",
                static_cast<unsigned long long>(matrix.fingerprint));
  const std::vector<std::size_t> cases = shard_cases(matrix.size(), shard);
  bool all = true;
  std::size_t done = 0;
  for (const std::size_t k : cases) {
    const QtgCase c = matrix.at(k);
    setup::ConditionSettings s = base;
    s.scene = c.scene_file;
    s.background = c.background;
    s.sky.time = c.time;
    s.visibility_mode = c.visibility_mode;
    const Result parameters = case_parameters(matrix, c);
    QtgCaseResult r;
    try {
      const host::DisplaySetup display = display_setting(c.display_file);
      if (matrix.test == "vgs") {
        s.rvr = c.setting;
        r = run_vgs_case(s, aircraft_file, c.height, display, false);
      } else {
        r = run_features_case(s, c.setting, display);
      }
    } catch (const setup::SettingError& e) {
      throw setup::setting_error(
          "--matrix", "case " + std::to_string(k) + " (" + parameters.dump() + "): " + e.what());
    }
    all = all && r.pass;
    const Result line = {{"case", k},           {"cases", matrix.size()},   {"matrix", fingerprint},
                         {"test", matrix.test}, {"parameters", parameters}, {"result", r.result},
                         {"pass", r.pass}};
    lines << line.dump() << '\n';
    lines.flush();
    if (progress) progress({k, matrix.size(), ++done, cases.size(), r.pass});
  }
  return all;
}

namespace {

// One line of a shard's file, checked: a qtg line, of the first line's matrix.
Result shard_line(const std::string& text, const std::string& where, const Result* first) {
  Result j;
  try {
    j = Result::parse(text);
  } catch (const Result::parse_error& e) {
    throw QtgMergeError(where + ": not a JSON line (" + e.what() + ")");
  }
  for (const char* key : {"case", "cases", "matrix", "test", "parameters", "result", "pass"}) {
    if (!j.is_object() || !j.contains(key)) {
      throw QtgMergeError(where + ": not a caligo qtg line (no '" + key + "')");
    }
  }
  if (!j["case"].is_number_unsigned() || !j["cases"].is_number_unsigned() ||
      !j["matrix"].is_string() || !j["pass"].is_boolean() || !j["test"].is_string()) {
    throw QtgMergeError(where + ": a key of the wrong type");
  }
  if (first != nullptr && (j["matrix"] != (*first)["matrix"] || j["cases"] != (*first)["cases"])) {
    throw QtgMergeError(where + ": from another matrix (" + j["matrix"].get<std::string>() +
                        ", not " + (*first)["matrix"].get<std::string>() + ")");
  }
  return j;
}

// Every case once: none twice, none past the end, none missing (at most ten listed).
void check_every_case_once(const std::vector<Result>& lines) {
  const std::size_t cases = lines.front()["cases"].get<std::size_t>();
  std::vector<std::size_t> missing;
  std::size_t next = 0;
  for (const Result& j : lines) {
    const std::size_t k = j["case"].get<std::size_t>();
    if (k < next) throw QtgMergeError("case " + std::to_string(k) + " appears twice");
    if (k >= cases) throw QtgMergeError("case " + std::to_string(k) + " past the matrix's end");
    for (; next < k; ++next) missing.push_back(next);
    next = k + 1;
  }
  for (; next < cases; ++next) missing.push_back(next);
  if (missing.empty()) return;
  std::string list;
  for (std::size_t i = 0; i < missing.size() && i < 10; ++i) {
    list += (i ? ", " : "") + std::to_string(missing[i]);
  }
  throw QtgMergeError(std::to_string(missing.size()) + " of " + std::to_string(cases) +
                      " cases missing (" + list + (missing.size() > 10 ? ", ..." : "") +
                      "): a shard not run or not given");
}

}  // namespace

std::vector<Result> read_qtg_shards(const std::vector<std::string>& files) {
  std::vector<Result> lines;
  for (const std::string& path : files) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw QtgMergeError("cannot read " + path);
    std::string text;
    for (int n = 1; std::getline(in, text); ++n) {
      if (text.empty()) continue;
      lines.push_back(shard_line(text, path + ":" + std::to_string(n),
                                 lines.empty() ? nullptr : &lines.front()));
    }
  }
  if (lines.empty()) throw QtgMergeError("no lines in the files given");
  std::sort(lines.begin(), lines.end(), [](const Result& a, const Result& b) {
    return a["case"].get<std::size_t>() < b["case"].get<std::size_t>();
  });
  check_every_case_once(lines);
  return lines;
}

Result qtg_merge_summary(const std::vector<Result>& lines) {
  std::size_t passed = 0;
  for (const Result& j : lines) passed += j["pass"].get<bool>() ? 1 : 0;
  return {{"test", lines.front()["test"]},   {"matrix", lines.front()["matrix"]},
          {"cases", lines.size()},           {"passed", passed},
          {"failed", lines.size() - passed}, {"pass", passed == lines.size()}};
}

namespace {

// A merged line's cells after its parameters: the VGS ends or the items passed, then each
// mode's pass (raster, calligraphic, mixed).
void report_cells(std::ostringstream& s, const std::string& test, const Result& r) {
  std::array<bool, 3> modes{true, true, true};
  constexpr std::array<const char*, 3> kModes{"raster", "calligraphic", "mixed"};
  if (test == "vgs") {
    s << "<td>" << r.value("vgs_near_m", 0.0) << "</td><td>" << r.value("vgs_far_m", 0.0)
      << "</td>";
    for (std::size_t k = 0; k < kModes.size(); ++k) {
      modes[k] = r["modes"][kModes[k]]["pass"].get<bool>();
    }
  } else {
    int applicable = 0, ok = 0;
    for (const Result& item : r["items"]) {
      if (!item["applicable"].get<bool>()) continue;
      ++applicable;
      ok += item["pass"].get<bool>() ? 1 : 0;
      for (std::size_t k = 0; k < kModes.size(); ++k) {
        modes[k] = modes[k] && item["modes"][kModes[k]]["pass"].get<bool>();
      }
    }
    s << "<td>" << ok << " / " << applicable << "</td>";
  }
  for (const bool m : modes) s << "<td>" << (m ? "pass" : "FAIL") << "</td>";
}

}  // namespace

std::string qtg_matrix_report_html(const std::vector<Result>& lines) {
  const std::string test = lines.front()["test"].get<std::string>();
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  std::size_t passed = 0;
  for (const Result& j : lines) passed += j["pass"].get<bool>() ? 1 : 0;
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
  for (const Result& j : lines) {
    const bool pass = j["pass"].get<bool>();
    std::string parameters;
    for (const auto& [key, value] : j["parameters"].items()) {
      parameters += (parameters.empty() ? "" : ", ") + key + " " + value.get<std::string>();
    }
    s << "<tr" << (pass ? "" : " class=\"fail\"") << "><td>" << j["case"].get<std::size_t>()
      << "</td><td>" << html_escape(parameters) << "</td>";
    report_cells(s, test, j["result"]);
    s << "<td>" << (pass ? "pass" : "FAIL") << "</td></tr>\n";
  }
  s << "</table></body></html>\n";
  return s.str();
}

std::string features_table_text(std::span<const FeatureResult> items, const QtgCaseResult& r) {
  std::string t;
  char line[512];
  std::snprintf(line, sizeof line, "%-5s %10s  %-14s %-14s %-14s %s\n", "item", "distance",
                "raster", "calligraphic", "mixed", "result");
  t += line;
  for (const FeatureResult& f : items) {
    const auto cell = [&](std::size_t k) {
      return !f.applicable ? "-" : (f.modes[k].seen ? "seen" : "NOT SEEN");
    };
    std::snprintf(line, sizeof line, "%-5s %8.0f m  %-14s %-14s %-14s %s  %s\n",
                  f.item.item.c_str(), f.item.distance_m, cell(0), cell(1), cell(2),
                  !f.applicable ? "n/a" : (f.pass ? "pass" : "FAIL"), f.item.description.c_str());
    t += line;
  }
  std::snprintf(line, sizeof line, "visibility %.0f m (%s), RVR read %.0f m: %s\n",
                r.result["visibility_m"].get<double>(),
                r.result["visibility_as"] == "mor" ? "MOR" : "flight visibility",
                r.result["conditions"]["rvr_m"].get<double>(), r.pass ? "pass" : "FAIL");
  return t + line;
}

}  // namespace caligo::emulator
