// `caligo calligraphic`: one field of the calligraphic path per channel; `caligo ilda info`.
#include "calligraphic_command.hpp"

#include <algorithm>
#include <memory>

#include "caligo/calligraphic/display_list.hpp"
#include "caligo/calligraphic/ilda.hpp"
#include "caligo/core/scheduler.hpp"
#include "caligo/core/toml_reader.hpp"
#include "condition_args.hpp"
#include "display_command.hpp"

namespace caligo::cli {
namespace {

void add_info_command(CLI::App& ilda) {
  struct Args {
    std::string file;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = ilda.add_subcommand("info", "frames, points, blanked points and format of a file");
  cmd->add_option("FILE", args->file, "ILDA file (.ild)")->required();
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->callback([args] {
    calligraphic::IldaFile f;
    try {
      f = calligraphic::read_ilda(args->file);
    } catch (const calligraphic::IldaError& e) {
      throw UsageError(e.what());
    }
    std::size_t points = 0, blanked = 0;
    Json formats = Json::array();
    for (const calligraphic::IldaFrame& fr : f.frames) {
      points += fr.points.size();
      for (const calligraphic::IldaPoint& p : fr.points) blanked += p.blanked ? 1 : 0;
      if (std::find(formats.begin(), formats.end(), fr.format) == formats.end()) {
        formats.push_back(fr.format);
      }
    }
    Json out;
    out["file"] = args->file;
    out["frames"] = f.frames.size();
    out["points"] = points;
    out["blanked"] = blanked;
    if (formats.size() == 1) {
      out["format"] = formats[0];
    } else {
      out["format"] = formats;
    }
    out["palette_colours"] = f.palette.size();
    print_result(out, args->json);
  });
}

}  // namespace

// Each point of a field in beam order: its light, DAC codes, intensity code and what the code
// carries (lx), each gun's share.
Json field_points_json(const calligraphic::Field& f,
                       const calligraphic::CalligraphicProjector& projector) {
  const calligraphic::IntensityEncoding enc = projector.encoding();
  Json out = Json::array();
  for (const calligraphic::FieldPoint& p : f.points) {
    out.push_back({{"light_id", p.light_id},
                   {"dac_x", p.dac_x},
                   {"dac_y", p.dac_y},
                   {"code", p.code},
                   {"code_energy_lx", enc.energy(p.code)},
                   {"gun", {p.colour.gun[0], p.colour.gun[1], p.colour.gun[2]}}});
  }
  return out;
}

void add_calligraphic_command(CLI::App& app) {
  struct Args {
    ConditionArgs conditions;
    std::string display = "default";
    std::string ilda;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "calligraphic",
      "one calligraphic field per channel: the scheduler's calligraphic lights as coded beam "
      "dwells, in beam order, inside the projector's time budget");
  args->conditions.add(*cmd);
  cmd->add_option("--display", args->display,
                  "display file with a [calligraphic] table (docs/calligraphic.md) or 'default'")
      ->capture_default_str();
  cmd->add_option("--ilda", args->ilda, "write the fields as ILDA format 5, one frame a channel");
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->callback([args] {
    PipelineSetup setup = args->conditions.resolve();
    const host::DisplaySetup display_setup = display_setup_from_option(args->display);
    const raster::DisplayProfile& display = display_setup.profile;
    const calligraphic::CalligraphicProjector& projector = projector_of(display_setup);
    // The host frame without video: the fields over the displayed background at each light.
    const auto host = host_of_display(setup, display, projector, args->conditions.channels);
    const host::HostFrame frame = host->frame(setup.conditions, setup.eye, 0, nullptr, false);

    Json channels = Json::array();
    std::vector<calligraphic::IldaFrame> frames;
    std::size_t points = 0, shed = 0;
    int clipped = 0;
    const calligraphic::Field* busiest = nullptr;
    for (std::size_t k = 0; k < setup.channels.size(); ++k) {
      const Channel& ch = setup.channels[k];
      const calligraphic::Field& f = frame.channels[k].field;
      points += f.points.size(), shed += f.shed_to_raster.size(), clipped += f.clipped;
      if (busiest == nullptr || f.used_s > busiest->used_s) busiest = &f;
      channels.push_back({{"name", ch.name},
                          {"points", f.points.size()},
                          {"shed_to_raster", f.shed_to_raster.size()},
                          {"outside_deflection", f.outside_deflection},
                          {"clipped", f.clipped},
                          {"budget_s", f.budget_s},
                          {"used_s", f.used_s},
                          {"slew_s", f.slew_s},
                          {"settle_s", f.settle_s},
                          {"dwell_s", f.dwell_s},
                          {"min_code", f.min_code},
                          {"max_code", f.max_code},
                          {"improving_moves", f.improving_moves},
                          {"field", field_points_json(f, projector)}});
      frames.push_back(calligraphic::field_to_ilda(
          f, "ch " + std::to_string(k + 1), static_cast<std::uint16_t>(k),
          static_cast<std::uint16_t>(setup.channels.size())));
    }
    std::uint16_t min_code = 0xffff, max_code = 0;
    for (const host::HostChannel& c : frame.channels) {
      const calligraphic::Field& f = c.field;
      if (f.points.empty()) continue;
      min_code = std::min(min_code, f.min_code), max_code = std::max(max_code, f.max_code);
    }
    if (points == 0) min_code = 0;
    if (!args->ilda.empty()) {
      try {
        calligraphic::write_ilda(args->ilda, frames);
      } catch (const calligraphic::IldaError& e) {
        throw UsageError(std::string("--ilda: ") + e.what());
      }
    }
    Json out;
    out["display"] = projector.name;
    out["points"] = points;
    out["shed_to_raster"] = shed;
    out["clipped"] = clipped;
    out["budget_s"] = projector.field_budget_s;
    out["used_s"] = busiest ? busiest->used_s : 0.0;
    out["slew_s"] = busiest ? busiest->slew_s : 0.0;
    out["dwell_s"] = busiest ? busiest->dwell_s : 0.0;
    out["settle_s"] = busiest ? busiest->settle_s : 0.0;
    out["max_code"] = max_code;
    out["min_code"] = min_code;
    out["scheduled_calligraphic"] = frame.schedule.counts.calligraphic;
    if (!args->ilda.empty()) out["ilda"] = args->ilda;
    out["channels"] = channels;
    out["conditions"] = conditions_json(setup);
    print_result(out, args->json);
  });
}

void add_ilda_command(CLI::App& app) {
  auto* ilda = app.add_subcommand("ilda", "ILDA Image Data Transfer Format files");
  ilda->require_subcommand(1);
  add_info_command(*ilda);
}

}  // namespace caligo::cli
