// Colour on both paths through the whole emulated hybrid display (issue 19's acceptance): a
// BT.709 display and a wide-gamut (P3) one, each with a three-laser calligraphic projector of its
// own primaries. In every mode, every light drawn in colour and seen well above threshold shows
// its path's colour within 0.01 in u'v' (and the scene's where the gamut holds it), the same light
// measured on the raster and on the beam agrees within 0.005, and luminance and RVR pass as they
// did in white.
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "caligo/calligraphic/projector.hpp"
#include "caligo/core/conditions.hpp"
#include "caligo/core/scene.hpp"
#include "caligo/core/threshold.hpp"
#include "caligo/core/toml_reader.hpp"
#include "caligo/emulator/verifier.hpp"
#include "caligo/raster/display.hpp"

namespace caligo::emulator {
namespace {

struct Case {
  const char* display;  // "default" (BT.709) or a file of tests/data
  double background_cd_m2;
};

class ColourOnBothPaths : public ::testing::TestWithParam<Case> {};

TEST_P(ColourOnBothPaths, EveryLightShowsItsColourAndThePathsAgree) {
  // The projector of the P3 test display: three lasers, 635 / 532 / 465 nm.
  const std::string laser_file = std::string(CALIGO_TEST_DATA_DIR) + "/hybrid_raised_black.toml";
  const auto projector = calligraphic::parse_projector(
      toml_support::read_text_file<calligraphic::ProjectorError>(laser_file, "display file"),
      laser_file);
  ASSERT_TRUE(projector && projector->primaries);
  const std::string name = GetParam().display;
  const raster::DisplayProfile display =
      name == "default" ? raster::default_display()
                        : raster::load_display(std::string(CALIGO_TEST_DATA_DIR) + "/" + name);
  ASSERT_NE(display.primaries, *projector->primaries);

  const Scene scene = default_scene();
  const IcaoThreshold icao;
  ConditionInputs in;
  in.rvr = feet(1200.0);
  in.background = CandelaPerM2(GetParam().background_cd_m2);
  const Conditions c = resolve_conditions(scene, icao, in);
  const EyePoint eye = eye_on_approach(scene.runway_ends[0], Metres(250.0));
  const HybridEmulator emu(scene, raster::display_channels(display, 1), display, *projector, icao);
  const Verification v = verify(emu, c, eye);

  int beam_checked = 0, raster_checked = 0, raster_out_of_gamut = 0;
  for (const ModeVerification& m : v.modes) {
    for (const LightMeasurement& l : m.lights) {
      if (!l.colour_drawn || !l.colour_measured || l.display_visibility < 10.0) continue;
      if (l.path == DisplayPath::calligraphic) {
        ++beam_checked;
        EXPECT_TRUE(l.in_gamut) << l.id;  // the lasers hold every Annex 14 nominal colour
      } else {
        ++raster_checked;
        raster_out_of_gamut += !l.in_gamut;
      }
    }
  }
  std::printf(
      "%s, B %g cd/m2: %d raster and %d beam lights checked (%d out of the raster gamut); worst "
      "du'v' vs shown %.2e, vs specified %.2e; %d lights on both paths, worst du'v' %.2e; "
      "energy %.2f %%\n",
      name.c_str(), GetParam().background_cd_m2, raster_checked, beam_checked, raster_out_of_gamut,
      v.colour_max_error_uv, v.colour_specified_max_error_uv, v.colour_paths_compared,
      v.colour_paths_max_error_uv, 100.0 * v.max_energy_error);
  EXPECT_GE(beam_checked, 20);
  EXPECT_GE(raster_checked, 20);
  if (name == "default") {
    EXPECT_GT(raster_out_of_gamut, 0);  // red and green are beyond BT.709
  }
  EXPECT_GE(v.colour_paths_compared, 10);
  EXPECT_LE(v.colour_paths_max_error_uv, 0.005);
  EXPECT_LE(v.colour_max_error_uv, 0.01);
  EXPECT_LE(v.colour_specified_max_error_uv, 0.01);
  EXPECT_TRUE(v.colour_pass);
  EXPECT_TRUE(v.energy_pass);
  EXPECT_TRUE(v.pass);
}

INSTANTIATE_TEST_SUITE_P(Displays, ColourOnBothPaths,
                         ::testing::Values(Case{"default", 1e-3},
                                           Case{"hybrid_raised_black.toml", 1e-3},
                                           Case{"hybrid_raised_black.toml", 1000.0}),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           return std::string(std::string(i.param.display) == "default" ? "bt709"
                                                                                        : "p3") +
                                  (i.param.background_cd_m2 < 1.0 ? "_night" : "_day");
                         });

}  // namespace
}  // namespace caligo::emulator
