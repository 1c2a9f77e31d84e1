#include "caligo/raster/framebuffer.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace caligo::raster {
namespace {

TEST(HdrFrame, PixelSolidAnglesAddUpToTheFrustum) {
  const HdrFrame f(192, 108, 60.0, 35.98);
  double sum = 0.0;
  for (int y = 0; y < f.height(); ++y) {
    for (int x = 0; x < f.width(); ++x) sum += f.pixel_solid_angle(x, y).value();
  }
  const double th = std::tan(30.0 * kDeg), tv = std::tan(35.98 / 2 * kDeg);
  EXPECT_NEAR(sum, 4.0 * std::atan(th * tv / std::sqrt(1 + th * th + tv * tv)), 1e-12);
  // The centre pixel: about the square of the pixel angle.
  const double p = f.pixel_angle().value();
  EXPECT_NEAR(f.pixel_solid_angle(96, 54).value() / (p * p), 1.0, 1e-3);
  // Off-centre pixels subtend less (cos³ falloff of a flat image plane).
  EXPECT_LT(f.pixel_solid_angle(0, 0).value(), f.pixel_solid_angle(96, 54).value());
}

TEST(Profiles, FromOnePixelUpToFiveArcMinutes) {
  const HdrFrame f(1920, 1080, 60.0, 35.98);
  const ProfileSet set(f);
  ASSERT_GE(set.profiles().size(), 2u);
  for (const PointSpreadProfile& p : set.profiles()) {
    EXPECT_LE(to_arc_minutes(set.size(p)), 5.0 + 1e-9);
  }
  // The smallest is one pixel at the centre of a rectilinear frame: 2 tan(30°)/1920 rad.
  EXPECT_NEAR(set.size(set.profiles().front()).value(), 2.0 * std::tan(30.0 * kDeg) / 1920.0,
              1e-12);
  const PointSpreadProfile& big = set.select(arc_minutes(100.0));
  EXPECT_EQ(&big, &set.profiles().back());
  EXPECT_EQ(&set.select(arc_minutes(0.01)), &set.profiles().front());
}

TEST(Splat, EveryProfileDeliversItsIlluminanceAtAnySubPixelOffset) {
  HdrFrame f(256, 256, 20.0, 20.0);
  const ProfileSet set(f, arc_minutes(30.0));
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const PointSpreadProfile& p : set.profiles()) {
    for (int k = 0; k < 8; ++k) {
      f.fill(CandelaPerM2(0.0));
      const double x = 128.0 + (k < 4 ? k * 0.25 : u(rng)), y = 100.0 + u(rng);
      const Lux e(3.7e-6);
      const Lux inside = splat(f, x, y, e, p);
      EXPECT_NEAR(inside.value() / e.value(), 1.0, 1e-9);
      EXPECT_NEAR(f.excess_illuminance(CandelaPerM2(0.0)).value() / e.value(), 1.0, 5e-3)
          << "sigma " << p.sigma_px() << " at " << x << ", " << y;
    }
  }
}

TEST(Splat, AtTheFrameEdgeOnlyWhatFallsOutsideIsLost) {
  HdrFrame f(128, 128, 20.0, 20.0);
  const PointSpreadProfile p(2.0, 9);
  const Lux e(1e-5);
  // Centred on the left edge: half the light falls outside.
  const Lux inside = splat(f, 0.0, 64.5, e, p);
  EXPECT_NEAR(inside.value() / e.value(), 0.5, 0.01);
  EXPECT_NEAR(f.excess_illuminance(CandelaPerM2(0.0)).value() / inside.value(), 1.0, 5e-3);
  // Entirely outside: nothing lands, nothing breaks.
  f.fill(CandelaPerM2(0.0));
  EXPECT_EQ(splat(f, -100.0, -100.0, e, p).value(), 0.0);
  EXPECT_EQ(f.excess_illuminance(CandelaPerM2(0.0)).value(), 0.0);
}

TEST(Splat, RefusesBadInput) {
  HdrFrame f(16, 16, 10.0, 10.0);
  const PointSpreadProfile p(1.0, 5);
  EXPECT_THROW((void)splat(f, NAN, 1.0, Lux(1.0), p), std::invalid_argument);
  EXPECT_THROW((void)splat(f, 1.0, 1.0, Lux(-1.0), p), std::invalid_argument);
  EXPECT_THROW(PointSpreadProfile(0.0, 5), std::invalid_argument);
  EXPECT_THROW(PointSpreadProfile(1.0, 0), std::invalid_argument);
  EXPECT_THROW(PointSpreadProfile(NAN, 5), std::invalid_argument);
  EXPECT_THROW(HdrFrame(0, 16, 10.0, 10.0), std::invalid_argument);
}

}  // namespace
}  // namespace caligo::raster
