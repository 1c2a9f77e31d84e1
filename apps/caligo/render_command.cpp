// `caligo render`: one frame of the raster HDR path, every channel side by side.

#include "commands.hpp"
#include "options.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <variant>

#include "caligo/host/frame_images.hpp"
#include "caligo/host/hybrid_host.hpp"
#include "caligo/raster/dither.hpp"
#include "caligo/raster/image_io.hpp"

namespace caligo::cli {
namespace {

struct RenderArgs {
  ConditionArgs conditions;
  std::string display = "default";
  std::uint64_t frame = 0;
  int samples = 1;
  bool all_raster = false;
  std::string out, exr;
  std::string background_exr, background_layer = "scene.Y";
  bool json = false;
};

void render_command(const RenderArgs& args) {
  PipelineSetup setup = args.conditions.resolve();
  const host::DisplaySetup display_setup = load_display_setting(args.display);
  const raster::DisplayProfile& display = display_setup.profile;
  Json background_source;
  if (!args.background_exr.empty()) {
    background_source =
        setup::load_background_exr(args.background_exr, args.background_layer, display, setup);
  }
  // The host frame: every channel a display of this profile, side by side; with the display's
  // projector (unless --all-raster, or the file has none) the calligraphic lights go to the
  // beam and the video is what is drawn under them.
  host::HostOptions options;
  options.samples = args.samples;
  const auto host =
      make_pipeline_host(setup, display, args.all_raster ? std::nullopt : display_setup.projector,
                         args.conditions.channels, options);
  const host::HostFrame frame = host->frame(setup.conditions, setup.eye, args.frame);

  const host::FrameImages images = host::frame_images(frame, display, !args.exr.empty());
  host::FrameSummary summary = host::frame_summary(frame, display, setup.channels);
  const Stopwatch writing;
  try {
    raster::write_png_rgb8(args.out, images.width, images.height, images.video);
    if (!args.exr.empty()) {
      std::vector<raster::ExrNamedAttribute> attrs = exr_condition_attributes(setup, display);
      attrs.push_back({"caligo.display_background_cd_m2", summary.display_background_cd_m2});
      attrs.push_back({"caligo.frame", static_cast<double>(args.frame)});
      attrs.push_back({"caligo.channels", static_cast<double>(frame.channels.size())});
      raster::write_exr(args.exr, images.width, images.height, images.exr_layers(), attrs);
    }
  } catch (const raster::ImageError& e) {
    throw UsageError(e.what());
  }
  const double write_s = writing.seconds();

  Json& out = summary.result;
  out["frame"] = args.frame;
  out["out"] = args.out;
  if (!args.exr.empty()) out["exr"] = args.exr;
  if (!background_source.is_null()) out["background_exr"] = background_source;
  out["stage_s"] = {{"schedule", frame.stage_s.schedule}, {"field", frame.stage_s.field},
                    {"surfaces", frame.stage_s.surfaces}, {"lights", frame.stage_s.lights},
                    {"video", frame.stage_s.video},       {"write", write_s}};
  out["channels"] = summary.channels;
  out["conditions"] = conditions_result(setup);
  print_result(out, args.json);
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  auto* cmd = app.add_subcommand(
      "render",
      "one frame of the raster HDR path: surfaces in fog and the raster lights (with the "
      "display's projector, those its field sheds too), tone-mapped, calibrated and dithered to "
      "8-bit video for a display profile");
  args->conditions.add(*cmd);
  cmd->add_option("--display", args->display,
                  "display profile of every channel (TOML, docs/display-format.md) or 'default'")
      ->capture_default_str();
  cmd->add_option("--frame", args->frame, "frame number: the dither's temporal step")
      ->capture_default_str();
  cmd->add_option("--samples", args->samples, "surface rays per pixel per axis (1..8)")
      ->capture_default_str()
      ->check(CLI::Range(1, 8));
  cmd->add_flag("--all-raster", args->all_raster,
                "draw every light on the raster path (no calligraphic projector; a display file "
                "without a [calligraphic] table is raster-only anyway)");
  cmd->add_option("--out", args->out, "8-bit video, RGB PNG (docs/image-formats.md)")->required();
  cmd->add_option("--exr", args->exr,
                  "also write the scene-referred and display luminance (OpenEXR, cd/m2)");
  cmd->add_option("--background-exr", args->background_exr,
                  "the surfaces and fog from an image generator's frame: an OpenEXR of "
                  "scene-linear cd/m2, every channel side by side as --exr writes them; caligo's "
                  "lights are drawn over it (docs/image-formats.md)");
  cmd->add_option("--background-layer", args->background_layer,
                  "the layer of --background-exr that holds the luminance")
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->callback([args] { render_command(*args); });
}

}  // namespace caligo::cli
