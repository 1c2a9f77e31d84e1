// `caligo calligraphic`: one field of the calligraphic path per channel; `caligo ilda info`.

#include "commands.hpp"
#include "options.hpp"

#include <memory>

#include "caligo/calligraphic/ilda.hpp"
#include "caligo/calligraphic/results.hpp"
#include "caligo/host/frame_images.hpp"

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
    try {
      print_result(calligraphic::ilda_file_result(args->file, calligraphic::read_ilda(args->file)),
                   args->json);
    } catch (const calligraphic::IldaError& e) {
      throw UsageError(e.what());
    }
  });
}

}  // namespace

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
    const host::DisplaySetup display_setup = load_display_setting(args->display);
    const raster::DisplayProfile& display = display_setup.profile;
    const calligraphic::CalligraphicProjector& projector = require_projector_setting(display_setup);
    // The host frame without video: the fields over the displayed background at each light.
    const auto host = make_pipeline_host(setup, display, projector, args->conditions.channels);
    const host::HostFrame frame = host->frame(setup.conditions, setup.eye, 0, nullptr, false);

    if (!args->ilda.empty()) {
      parse_option("--ilda", args->ilda, [&](const std::string& path) {
        calligraphic::write_ilda(path, host::frame_ilda(frame));
        return 0;
      });
    }
    Json out = host::frame_fields_result(frame, setup.channels, projector);
    const Json channels = out["channels"];
    out.erase("channels");
    if (!args->ilda.empty()) out["ilda"] = args->ilda;
    out["channels"] = channels;
    out["conditions"] = conditions_result(setup);
    print_result(out, args->json);
  });
}

void add_ilda_command(CLI::App& app) {
  auto* ilda = app.add_subcommand("ilda", "ILDA Image Data Transfer Format files");
  ilda->require_subcommand(1);
  add_info_command(*ilda);
}

}  // namespace caligo::cli
