// Another project's test that links caligo: the default airport on an emulated hybrid display,
// checked the way caligo's own verifier checks it.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include <caligo/calligraphic/projector.hpp>
#include <caligo/core/conditions.hpp>
#include <caligo/core/scene.hpp>
#include <caligo/core/threshold.hpp>
#include <caligo/core/view.hpp>
#include <caligo/emulator/emulator.hpp>
#include <caligo/emulator/verifier.hpp>
#include <caligo/raster/display.hpp>

TEST(HybridDisplay, ShowsTheRvrTheInstructorSet) {
  const caligo::Scene scene = caligo::default_scene();
  const caligo::IcaoThreshold icao;
  const caligo::raster::DisplayProfile display = caligo::raster::default_display();

  // One forward channel, a display of the profile.
  std::vector<caligo::Channel> channels =
      caligo::side_by_side_channels(1, display.horizontal_fov_deg);
  channels[0].width_px = display.width_px;
  channels[0].height_px = display.height_px;
  channels[0].vertical_fov_deg = display.vertical_fov_deg();
  const caligo::emulator::HybridEmulator emulator(scene, channels, display,
                                                  caligo::calligraphic::default_projector(), icao);

  // The instructor sets CAT II by night; the eye stands on the runway at the aiming point.
  caligo::ConditionInputs in;
  in.rvr = caligo::feet(1200.0);
  in.background = caligo::CandelaPerM2(1e-3);
  const caligo::Conditions conditions = caligo::resolve_conditions(scene, icao, in);
  const caligo::EyePoint eye = caligo::eye_on_approach(scene.runway_ends[0], caligo::Metres(0.0));

  const caligo::emulator::Verification v = caligo::emulator::verify(emulator, conditions, eye);
  for (const auto& mode : v.modes) {
    std::printf("%-12s RVR seen %.1f m (set %.1f m), %d lights seen\n",
                std::string(caligo::emulator::to_string(mode.mode)).c_str(), mode.rvr_seen_m,
                v.rvr_set_m, mode.lights_seen);
    EXPECT_LE(std::fabs(mode.rvr_seen_m - v.rvr_set_m), v.edge_spacing_m);
  }
  EXPECT_LE(v.max_energy_error, 0.02);
  EXPECT_TRUE(v.pass);
}
