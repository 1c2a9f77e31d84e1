#include "caligo/raster/light_target.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace caligo::raster {
namespace {

// Threshold retention: a light at real-world threshold (V = 1) is at display threshold (V_d = 1)
// within 2 %, measured from the frame after the splat, for displayed backgrounds from night to the
// brightest fog the display shows, on the default display and on one with a raised black.
void expect_threshold_retained(const DisplayProfile& display) {
  const IcaoThreshold icao;
  HdrFrame frame(display.width_px, display.height_px, display.horizontal_fov_deg,
                 display.vertical_fov_deg());
  const ProfileSet profiles(frame);
  const double black = display.eotf.black().value(), peak = display.eotf.peak().value();
  for (double b = std::max(black, 1e-3); b <= 0.6 * peak; b *= 1.7) {
    for (double size_arcmin : {2.0, 3.5, 5.0}) {
      const RasterLightTarget t = raster_light_target(
          1.0, arc_minutes(size_arcmin), CandelaPerM2(b), icao, profiles, display.eotf);
      ASSERT_GE(t.ceiling, 1.0) << "B " << b;
      EXPECT_EQ(t.visibility, 1.0);
      frame.fill(CandelaPerM2(b));
      const double cx = frame.width() / 2 + 0.5, cy = frame.height() / 2 + 0.5;
      splat(frame, cx, cy, t.illuminance, *t.profile);
      // Only the footprint: the rest of the frame is exactly B.
      double excess = 0.0;
      const int r = t.profile->radius_px();
      for (int y = frame.height() / 2 - r - 1; y <= frame.height() / 2 + r + 1; ++y) {
        for (int x = frame.width() / 2 - r - 1; x <= frame.width() / 2 + r + 1; ++x) {
          excess += (frame.at(x, y) - b) * frame.pixel_solid_angle(x, y).value();
        }
      }
      EXPECT_NEAR(excess / t.display_threshold.value(), 1.0, 0.02) << "B " << b;
      // And the brightest pixel stays on the display.
      EXPECT_LE(frame.at(frame.width() / 2, frame.height() / 2), peak * (1 + 1e-6));
    }
  }
}

TEST(RasterLight, ThresholdRetainedOnTheDefaultDisplay) {
  expect_threshold_retained(default_display());
}

TEST(RasterLight, ThresholdRetainedOnARaisedBlackDisplay) {
  expect_threshold_retained(parse_display(R"(format = "caligo.display"
version = 1
[raster]
peak_cd_m2 = 30
black_cd_m2 = 0.5
eotf = { gamma = 2.4 }
)",
                                          "raised_black.toml"));
}

TEST(RasterLight, BrightLightsAreCompressedUnderTheCeilingAndCounted) {
  const IcaoThreshold icao;
  const DisplayProfile d = default_display();
  const HdrFrame frame(d.width_px, d.height_px, d.horizontal_fov_deg, d.vertical_fov_deg());
  const ProfileSet profiles(frame);
  const RasterLightTarget t =
      raster_light_target(1e7, arc_minutes(5.0), CandelaPerM2(8.0), icao, profiles, d.eotf);
  EXPECT_TRUE(t.clipped);
  EXPECT_LE(t.visibility, t.ceiling);
  EXPECT_GT(t.visibility, 1.0);
  const RasterLightTarget dim =
      raster_light_target(2.0, arc_minutes(5.0), CandelaPerM2(8.0), icao, profiles, d.eotf);
  EXPECT_FALSE(dim.clipped);
  EXPECT_EQ(dim.visibility, 2.0);
}

}  // namespace
}  // namespace caligo::raster
