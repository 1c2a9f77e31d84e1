// `caligo display-threshold`: the paper's 12.54 / 8.47 cd/m² check, on any display profile.

#include "commands.hpp"
#include "options.hpp"

#include <memory>

#include "caligo/raster/display.hpp"

namespace caligo::cli {

void add_display_command(CLI::App& app) {
  struct Args {
    std::string display = "default";
    std::string background;
    std::string size_arcmin = "5";
    setup::ThresholdSettings threshold;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "display-threshold",
      "display luminance at which a light of a given size is just visible against the displayed "
      "background, and its drive value on a display profile");
  cmd->add_option("--display", args->display,
                  "display profile (TOML, docs/display-format.md) or "
                  "'default'")
      ->capture_default_str();
  cmd->add_option("--background", args->background,
                  "displayed background luminance (cd/m2, nt, fL), e.g. 8cd/m2")
      ->required();
  cmd->add_option("--size-arcmin", args->size_arcmin, "angular diameter of the light (arc-minutes)")
      ->capture_default_str();
  add_threshold_options(*cmd, args->threshold, "--threshold", false);
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->callback([args] {
    const raster::DisplayProfile display = load_display_setting(args->display).profile;
    const CandelaPerM2 b = parse_option("--background", args->background, parse_luminance);
    const double size = parse_positive_number("--size-arcmin", args->size_arcmin);
    const auto model = args->threshold.build();
    const Radians diameter = arc_minutes(size);
    const Lux et = model->threshold(b, diameter);
    const Steradians omega = disc_solid_angle(diameter);
    const CandelaPerM2 at_threshold = threshold_luminance(*model, b, diameter);
    const raster::Eotf& eotf = display.eotf;
    Json out;
    out["display"] = display.name;
    out["peak_cd_m2"] = eotf.peak().value();
    out["black_cd_m2"] = eotf.black().value();
    out["threshold_model"] = std::string(model->name());
    out["background_cd_m2"] = b.value();
    out["size_arcmin"] = size;
    out["solid_angle_sr"] = omega.value();
    out["threshold_lx"] = et.value();
    out["threshold_luminance_cd_m2"] = at_threshold.value();
    out["background_drive"] = eotf.drive(b);
    out["threshold_drive"] = eotf.drive(at_threshold);
    out["background_in_range"] = b >= eotf.black() && b <= eotf.peak();
    out["threshold_reachable"] = at_threshold <= eotf.peak();
    out["headroom_cd_m2"] = eotf.peak().value() - at_threshold.value();
    print_result(out, args->json);
  });
}

}  // namespace caligo::cli
