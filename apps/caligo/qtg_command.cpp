// `caligo qtg vgs` and `caligo qtg features`: the FAA Part 60 visual tests on the emulated
// display (emulator/qtg.hpp, docs/qtg.md).
#include "qtg_command.hpp"

#include <cstdio>
#include <memory>

#include "caligo/core/approach.hpp"
#include "caligo/emulator/qtg.hpp"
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
                                                      const std::string& display_option,
                                                      const Channel& channel) {
  return std::make_unique<emulator::HybridEmulator>(
      setup.scene, std::vector<Channel>{channel}, display_from_option(display_option),
      projector_from_option(display_option), *setup.threshold);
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

void add_vgs(CLI::App& qtg) {
  struct Args {
    ConditionArgs conditions;
    std::string aircraft, height = "100ft", display = "default", report;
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
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->callback([args] {
    PipelineSetup setup = args->conditions.resolve();
    const AircraftGeometry aircraft = aircraft_from_option(args->aircraft);
    const Metres height = parse_option("--height", args->height, parse_length);
    ApproachPosition position;
    try {
      position = approach_position(setup.scene.runway_ends.at(setup.conditions.runway_end),
                                   aircraft, height);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--height: ") + e.what());
    }
    const raster::DisplayProfile display = display_from_option(args->display);
    const Channel channel =
        emulator::cockpit_channel(raster::display_channels(display, 1).front(), aircraft);
    const auto emu = emulator_on(setup, args->display, channel);
    const emulator::VgsResult r =
        emulator::run_vgs(*emu, setup.scene, setup.conditions, position, setup.inputs.instrument);
    Json out = vgs_json(r);
    out["aircraft"] = aircraft.name;
    setup.eye = position.eye;
    if (!args->report.empty()) {
      write_text(args->report, emulator::vgs_report_html(r, "caligo qtg vgs: " + aircraft.name),
                 "--report");
      out["report"] = args->report;
    }
    out["conditions"] = conditions_json(setup);
    if (args->json) {
      print_result(out, true);
    } else {
      // The table a QTG page shows; every value in the JSON.
      Json brief = out;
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
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->callback([args] {
    PipelineSetup setup = args->conditions.resolve();
    // As the MOR (the RVR instrument's view of it), or in flight mode as the flight visibility.
    const Metres visibility = parse_option("--visibility", args->visibility, parse_length);
    if (setup.inputs.visibility_mode == VisibilityMode::flight) {
      setup.inputs.rvr = visibility;
    } else {
      setup.inputs.mor = visibility;
    }
    setup.conditions = resolve_or_usage(setup.scene, *setup.threshold, setup.inputs);
    setup.rvr_m = setup.conditions.rvr.value();
    const raster::DisplayProfile display = display_from_option(args->display);
    const auto emu =
        emulator_on(setup, args->display, raster::display_channels(display, 1).front());
    const std::vector<emulator::FeatureResult> results = emulator::run_features(
        *emu, setup.scene, setup.conditions, emulator::part60_feature_items());
    Json out = features_json(results);
    out["visibility_m"] = visibility.value();
    out["conditions"] = conditions_json(setup);
    if (args->json) {
      print_result(out, true);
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
      std::printf("visibility %.0f m (%s), RVR read %.0f m: %s\n", visibility.value(),
                  setup.inputs.mor ? "MOR" : "flight visibility", setup.rvr_m,
                  out["pass"].get<bool>() ? "pass" : "FAIL");
    }
    if (!out["pass"].get<bool>()) throw CheckFailed();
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
}

}  // namespace caligo::cli
