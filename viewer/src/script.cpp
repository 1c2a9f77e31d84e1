#include "caligo/viewer/script.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "caligo/core/lightpoint.hpp"

namespace caligo::viewer {
namespace {

struct Kind {
  std::string_view name;
  ActionKind kind;
  int min_args, max_args;
};
constexpr Kind kKinds[] = {
    {"rvr", ActionKind::rvr, 1, 1},
    {"time", ActionKind::time, 1, 1},
    {"background", ActionKind::background, 1, 1},
    {"step", ActionKind::step, 1, 1},
    {"mode", ActionKind::mode, 1, 1},
    {"eye", ActionKind::eye, 1, 1},
    {"heading", ActionKind::heading, 1, 1},
    {"pitch", ActionKind::pitch, 1, 1},
    {"forward", ActionKind::forward, 1, 1},
    {"climb", ActionKind::climb, 1, 1},
    {"channel", ActionKind::channel, 1, 1},
    {"view", ActionKind::view, 1, 1},
    {"pick", ActionKind::pick, 2, 3},
    {"screenshot", ActionKind::screenshot, 1, 1},
    {"play", ActionKind::play, 0, 0},
    {"pause", ActionKind::pause, 0, 0},
    {"seek", ActionKind::seek, 1, 1},
    {"quit", ActionKind::quit, 0, 0},
    {"threshold-point", ActionKind::threshold_point, 3, 3},
    {"threshold-add", ActionKind::threshold_add, 2, 2},
    {"threshold-remove", ActionKind::threshold_remove, 1, 1},
    {"light", ActionKind::light, 3, 3},
    {"undo", ActionKind::undo, 0, 0},
    {"redo", ActionKind::redo, 0, 0},
    {"save-threshold", ActionKind::save_threshold, 1, 1},
    {"save-lights", ActionKind::save_lights, 1, 1},
    {"load-threshold", ActionKind::load_threshold, 1, 1},
    {"load-lights", ActionKind::load_lights, 1, 1},
    {"dump-lights", ActionKind::dump_lights, 1, 1},
};

[[noreturn]] void fail(const std::string& name, int line, const std::string& what) {
  throw ScriptError(name + ":" + std::to_string(line) + ": " + what);
}

std::optional<double> number(std::string_view s) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

// One line of a script, its words, and the errors that name its file and line.
struct Line {
  const std::string& name;
  int number;
  std::vector<std::string> w;
  [[noreturn]] void fail(const std::string& why) const { viewer::fail(name, number, why); }
  [[nodiscard]] double number_of(const std::string& s, const char* what) const {
    const auto v = viewer::number(s);
    if (!v) fail("'" + s + "' is not a number (" + what + ")");
    return *v;
  }
  [[nodiscard]] const std::string& arg() const { return w[2]; }
};

// The line's time (not before `last_t`), its action and the number of its arguments.
const Kind& read_head(const Line& l, double& last_t, ScriptAction& a) {
  std::string t_text = l.w[0];
  if (!t_text.empty() && t_text.back() == 's') t_text.pop_back();
  const auto t = number(t_text);
  if (!t || *t < 0.0 || *t > 1e6) {
    l.fail("'" + l.w[0] + "' is not a time in seconds (0..1e6), e.g. 0 or 2.5s");
  }
  if (*t < last_t) l.fail("time " + l.w[0] + " is before the action above it");
  last_t = *t;
  if (l.w.size() < 2) l.fail("a time needs an action after it");
  const Kind* kind = nullptr;
  for (const Kind& k : kKinds) {
    if (k.name == l.w[1]) kind = &k;
  }
  if (kind == nullptr) {
    std::string names;
    for (const Kind& k : kKinds) names += (names.empty() ? "" : ", ") + std::string(k.name);
    l.fail("unknown action '" + l.w[1] + "' (one of: " + names + ")");
  }
  const int args = static_cast<int>(l.w.size()) - 2;
  if (args < kind->min_args || args > kind->max_args) {
    l.fail(std::string(kind->name) + " takes " + std::to_string(kind->min_args) +
           (kind->max_args != kind->min_args ? ".." + std::to_string(kind->max_args) : "") +
           " argument(s), not " + std::to_string(args));
  }
  a.t_s = *t, a.kind = kind->kind, a.line = l.number;
  return *kind;
}

// eye E,N,U in metres.
void read_eye(const Line& l, ScriptAction& a) {
  const std::string& arg = l.arg();
  double v[3];
  std::size_t at = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t comma = arg.find(',', at);
    if ((k < 2) != (comma != std::string::npos)) l.fail("eye needs E,N,U in metres, e.g. 0,-300,5");
    v[k] = l.number_of(arg.substr(at, comma == std::string::npos ? std::string::npos : comma - at),
                       "metres");
    at = comma + 1;
  }
  a.east_m = v[0], a.north_m = v[1], a.up_m = v[2];
}

// threshold-point K LOG10_B LOG10_E, threshold-remove K, threshold-add LOG10_B LOG10_E.
void read_threshold_edit(const Line& l, ScriptAction& a) {
  if (a.kind != ActionKind::threshold_add) {
    const double k = l.number_of(l.arg(), "a control point, from 1");
    if (!(k >= 1.0 && k <= 1000.0 && k == std::floor(k))) {
      l.fail("a control point is a number 1, 2, ... (from the lowest B)");
    }
    a.point = static_cast<int>(k);
    if (a.kind == ActionKind::threshold_remove) return;
  }
  const std::size_t first = a.kind == ActionKind::threshold_add ? 2 : 3;
  a.log10_background = l.number_of(l.w[first], "log10 cd/m2");
  a.log10_threshold = l.number_of(l.w[first + 1], "log10 lx");
}

// light KIND|id=N PROPERTY VALUE.
void read_light_edit(const Line& l, ScriptAction& a) {
  const std::string& arg = l.arg();
  if (arg.rfind("id=", 0) == 0) {
    const double id = l.number_of(arg.substr(3), "a light id");
    if (!(id >= 0.0 && id <= 4294967295.0 && id == std::floor(id))) {
      l.fail("a light id is id=0, id=1, ...");
    }
    a.by_id = true, a.light_id = static_cast<std::uint32_t>(id);
  } else {
    (void)parse_light_kind(arg);  // refused here, naming the kinds
    a.text = arg;
  }
  a.property = l.w[3];
  if (a.property != "candela" && a.property != "lens" && a.property != "beam-h" &&
      a.property != "beam-v") {
    l.fail("light property must be candela, lens, beam-h or beam-v");
  }
  a.value = l.number_of(l.w[4], a.property == "candela" ? "cd"
                                : a.property == "lens"  ? "metres"
                                                        : "degrees");
  if (!(a.value > 0.0)) l.fail("a light property must be > 0");
}

// The action's arguments by its kind (their count already checked).
void read_arguments(const Line& l, ScriptAction& a) {
  const std::string arg = l.w.size() > 2 ? l.w[2] : "";
  switch (a.kind) {
    case ActionKind::rvr:
      a.value = parse_length(arg).value();
      break;
    case ActionKind::time:
      a.time = parse_iso8601(arg);
      break;
    case ActionKind::background:
      a.value = l.number_of(arg, "cd/m2");
      if (!(a.value > 0.0)) l.fail("background must be > 0 cd/m2");
      break;
    case ActionKind::mode:
      a.mode = emulator::parse_draw_mode(arg);
      break;
    case ActionKind::eye:
      read_eye(l, a);
      break;
    case ActionKind::heading:
    case ActionKind::pitch:
      a.value = l.number_of(arg, "degrees");
      if (a.kind == ActionKind::pitch && std::fabs(a.value) > 89.0) {
        l.fail("pitch must lie in -89..89 degrees");
      }
      break;
    case ActionKind::forward:
    case ActionKind::climb: {
      const bool negative = !arg.empty() && arg[0] == '-';
      const double m = parse_length(negative ? arg.substr(1) : arg).value();
      a.value = negative ? -m : m;
      break;
    }
    case ActionKind::channel:
      if (arg == "all") break;
      a.channel = static_cast<int>(l.number_of(arg, "channel"));
      if (a.channel < 0 || std::to_string(a.channel) != arg) {
        l.fail("channel must be a channel number (0, 1, ...) or 'all'");
      }
      break;
    case ActionKind::view:
      if (arg != "display" && arg != "visibility") l.fail("view must be 'display' or 'visibility'");
      a.visibility_view = arg == "visibility";
      break;
    case ActionKind::pick:
      a.x_px = l.number_of(l.w[2], "pixels");
      a.y_px = l.number_of(l.w[3], "pixels");
      a.channel = l.w.size() == 5 ? static_cast<int>(l.number_of(l.w[4], "channel")) : 0;
      if (a.channel < 0) l.fail("channel must be 0 or more");
      break;
    case ActionKind::seek:
      a.value = l.number_of(arg, "seconds");
      if (a.value < 0.0) l.fail("seek must be >= 0 s");
      break;
    case ActionKind::threshold_point:
    case ActionKind::threshold_remove:
    case ActionKind::threshold_add:
      read_threshold_edit(l, a);
      break;
    case ActionKind::light:
      read_light_edit(l, a);
      break;
    case ActionKind::step:
    case ActionKind::screenshot:
    case ActionKind::save_threshold:
    case ActionKind::save_lights:
    case ActionKind::load_threshold:
    case ActionKind::load_lights:
    case ActionKind::dump_lights:
      a.text = arg;
      break;
    case ActionKind::play:
    case ActionKind::pause:
    case ActionKind::quit:
    case ActionKind::undo:
    case ActionKind::redo:
      break;
  }
}

}  // namespace

std::string_view to_string(ActionKind kind) {
  for (const Kind& k : kKinds) {
    if (k.kind == kind) return k.name;
  }
  return "?";
}

Script parse_script(std::string_view text, const std::string& name) {
  Script script;
  script.name = name;
  std::istringstream in{std::string(text)};
  std::string raw;
  int number = 0;
  double last_t = 0.0;
  while (std::getline(in, raw)) {
    ++number;
    if (const auto hash = raw.find('#'); hash != std::string::npos) raw.resize(hash);
    Line line{name, number, {}};
    std::istringstream words(raw);
    for (std::string s; words >> s;) line.w.push_back(s);
    if (line.w.empty()) continue;
    ScriptAction a;
    (void)read_head(line, last_t, a);
    try {
      read_arguments(line, a);
    } catch (const ScriptError&) {
      throw;
    } catch (const std::exception& e) {
      line.fail(e.what());
    }
    script.actions.push_back(std::move(a));
  }
  return script;
}

Script load_script(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw ScriptError(path + ": cannot read the script file");
  std::ostringstream s;
  s << f.rdbuf();
  return parse_script(s.str(), path);
}

}  // namespace caligo::viewer
