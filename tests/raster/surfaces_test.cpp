#include "caligo/raster/surfaces.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "caligo/core/atmosphere.hpp"
#include "caligo/core/conditions.hpp"
#include "caligo/core/threshold.hpp"

namespace caligo::raster {
namespace {

// Looking due north from 5 m above an empty, flat world.
EyePoint north_eye() {
  EyePoint e;
  e.up_m = 5.0;
  return e;
}

// The acceptance check: a black target at the RVR distance has contrast 0.05 against the
// horizon sky (Koschmieder) within 1 %, read from rendered pixels — the target's, and the sky's
// just above it.
TEST(Surfaces, BlackTargetHasKoschmiederContrastAtTheRvr) {
  Scene empty;
  for (double rvr : {200.0, 550.0, 1500.0}) {
    const double tall = 5.0 + rvr * std::tan(1.0 * kPi / 180.0);  // to 1° above the eye
    VerificationTarget target{0.0, rvr, 180.0, rvr * 0.05, tall, 0.0};
    const SurfaceRenderer r(empty, {}, {target});
    SurfaceLighting lit;
    lit.ambient = Lux(2000.0);
    lit.horizon = CandelaPerM2(3.0 * 2000.0 / (7.0 * kPi));
    lit.sigma = koschmieder_extinction(Metres(rvr));
    HdrFrame frame(101, 101, 4.0, 4.0);  // 0.04° pixels
    Channel ch;
    ch.horizontal_fov_deg = ch.vertical_fov_deg = 4.0;
    ch.width_px = ch.height_px = 101;
    const EyePoint eye = north_eye();
    r.render(frame, channel_basis(eye, ch), eye, lit);
    const double target_px = frame.at(50, 50), sky_px = frame.at(50, 2);
    EXPECT_EQ(sky_px, static_cast<float>(lit.horizon.value()));
    const double contrast = (sky_px - target_px) / sky_px;
    EXPECT_NEAR(contrast / 0.05, 1.0, 0.01) << "RVR " << rvr;
  }
}

// The same through the whole chain: the conditions of a day RVR (Koschmieder governs) and the
// sky luminance they imply.
TEST(Surfaces, BlackTargetThroughResolvedConditions) {
  const Scene scene = default_scene();
  const FaaThreshold faa;
  ConditionInputs in;
  in.rvr = Metres(600.0);
  in.background = CandelaPerM2(10000.0);  // a bright fog by day, the edge lights on step 1
  in.light_steps.all = 1;
  const Conditions c = resolve_conditions(scene, faa, in);
  const PerMetre sigma = c.extinction.sigma;
  ASSERT_EQ(c.extinction.governing, GoverningLaw::koschmieder);
  ASSERT_NEAR(sigma.value(), koschmieder_extinction(in.rvr).value(), 1e-12);
  const RunwayEnd& end = scene.runway_ends[c.runway_end];
  // A 20 m black board 600 m down the runway from the aiming point, facing the eye.
  EyePoint eye = eye_on_approach(end, Metres(0.0));
  const double h = end.heading_deg * kPi / 180.0;
  VerificationTarget target{eye.east_m + 600.0 * std::sin(h),
                            eye.north_m + 600.0 * std::cos(h),
                            end.heading_deg + 180.0,
                            20.0,
                            20.0,
                            0.0};
  const SurfaceRenderer r(scene, {}, {target});
  SurfaceLighting lit{Lux(7.0 * kPi * 3000.0 / 3.0), c.background, sigma};
  const double dir[3] = {std::sin(h), std::cos(h), 0.0};
  const double l = r.luminance(eye, dir, lit).value();
  EXPECT_NEAR((c.background.value() - l) / c.background.value() / 0.05, 1.0, 0.01);
}

TEST(Surfaces, LambertianGroundWithoutFog) {
  Scene empty;
  const SurfaceRenderer r(empty, SurfaceMaterials{0.25, 0.1, 0.6});
  SurfaceLighting lit{Lux(1000.0), CandelaPerM2(50.0), PerMetre(0.0)};
  const double down[3] = {0.0, 1.0, -0.5};
  EXPECT_DOUBLE_EQ(r.luminance(north_eye(), down, lit).value(), 0.25 * 1000.0 / kPi);
  // Up is the sky, whatever the fog.
  const double up[3] = {0.0, 1.0, 0.1};
  lit.sigma = PerMetre(0.01);
  EXPECT_EQ(r.luminance(north_eye(), up, lit).value(), 50.0);
  // In fog, the far ground fades into the horizon: no seam at the horizon.
  const double grazing[3] = {0.0, 1.0, -1e-5};
  EXPECT_NEAR(r.luminance(north_eye(), grazing, lit).value(), 50.0, 1e-9);
}

// Fog with height: the ground seen from above the layer through the optical depth of each ray,
// here integrated numerically along the ray (composite Simpson over σ(z), 20 000 steps) rather
// than by the profile's closed form; the airlight L_h (1 - e^-τ) with it.
TEST(Surfaces, InLayeredFogTheGroundFadesWithEachRaysOpticalDepth) {
  Scene empty;
  const SurfaceRenderer r(empty, SurfaceMaterials{0.2, 0.1, 0.6});
  FogProfile fog;
  fog.fog_sigma = PerMetre(0.02);
  fog.top = Metres(30.0);
  fog.transition_m = Metres(10.0);
  fog.air_sigma = PerMetre(0.0003);
  const double eye_h = 80.0;
  for (const FogTransition transition : {FogTransition::exponential, FogTransition::linear}) {
    fog.transition = transition;
    SurfaceLighting lit{Lux(500.0), CandelaPerM2(40.0), fog.fog_sigma, fog, 0.0};
    EyePoint eye;
    eye.up_m = eye_h;
    for (const double d : {60.0, 300.0, 800.0, 2000.0}) {
      const double dir[3] = {0.0, d, -eye_h};
      const double length = std::hypot(d, eye_h);
      const int n = 20000;
      double sum = 0.0;
      for (int k = 0; k <= n; ++k) {
        const double z = eye_h * (1.0 - static_cast<double>(k) / n);
        const double w = (k == 0 || k == n) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
        sum += w * fog.sigma_at(Metres(z)).value();
      }
      const double tau = sum * (length / n) / 3.0;
      const double expected = 0.2 * 500.0 / kPi * std::exp(-tau) + 40.0 * (1.0 - std::exp(-tau));
      EXPECT_NEAR(r.luminance(eye, dir, lit).value() / expected, 1.0, 1e-6)
          << to_string(transition) << " at " << d << " m, tau " << tau;
    }
    // The sky stays the horizon's.
    const double up[3] = {0.0, 1.0, 0.2};
    EXPECT_EQ(r.luminance(eye, up, lit).value(), 40.0);
  }
}

TEST(Surfaces, RunwayMarkingsWhereTheFaaPatternPutsThem) {
  const Scene scene = default_scene();
  const SurfaceMaterials m;
  const SurfaceRenderer r(scene, m);
  const RunwayEnd& e = scene.runway_ends.front();  // "28", 45 m wide: 6 threshold stripes a side
  const double h = e.heading_deg * kPi / 180.0;
  const auto at = [&](double along, double across) {
    return r.ground_reflectance(e.threshold_east_m + along * std::sin(h) + across * std::cos(h),
                                e.threshold_north_m + along * std::cos(h) - across * std::sin(h));
  };
  EXPECT_EQ(at(-50.0, 0.0), m.ground);         // before the threshold
  EXPECT_EQ(at(20.0, 40.0), m.ground);         // beside the runway
  EXPECT_EQ(at(3.0, 5.0), m.runway);           // between threshold and stripes
  EXPECT_EQ(at(20.0, 0.0), m.runway);          // the centre gap of the threshold stripes
  EXPECT_EQ(at(20.0, 1.75 + 0.5), m.marking);  // the first stripe right of the centre
  EXPECT_EQ(at(20.0, -(1.75 + 0.5)), m.marking);
  EXPECT_EQ(at(20.0, 1.75 + 1.75 + 0.5), m.runway);        // the space between stripes
  EXPECT_EQ(at(20.0, 1.75 + 10 * 1.75 + 0.5), m.marking);  // the sixth stripe
  EXPECT_EQ(at(20.0, 21.3), m.runway);                     // past it, before the side stripe
  EXPECT_EQ(at(20.0, 22.0), m.marking);                    // side stripe
  // "2" of "28" (left glyph): its top row is the far edge, all three columns painted.
  const double start = 6.1 + 45.7 + 12.2, left = -(2 * 6.1 + 4.6) / 2.0;
  EXPECT_EQ(at(start + 18.0, left + 1.0), m.marking);
  EXPECT_EQ(at(start + 18.0, left + 5.0), m.marking);
  // The "2"'s second row from the top paints only its right column.
  EXPECT_EQ(at(start + 13.0, left + 1.0), m.runway);
  EXPECT_EQ(at(start + 13.0, left + 5.0), m.marking);
  // Aiming point at 1000 ft, 11 m out; touchdown-zone bars at 500 ft.
  EXPECT_EQ(at(320.0, 15.0), m.marking);
  EXPECT_EQ(at(320.0, -15.0), m.marking);
  EXPECT_EQ(at(160.0, 11.5), m.marking);
  EXPECT_EQ(at(160.0, 5.0), m.runway);
  // Centreline stripes further on.
  const double cl = start + 18.3 + 12.2;
  EXPECT_EQ(at(cl + 10.0, 0.0), m.marking);
  EXPECT_EQ(at(cl + 40.0, 0.0), m.runway);
  EXPECT_EQ(at(cl + 70.0, 0.0), m.marking);
}

TEST(Surfaces, RefusesBadInput) {
  Scene empty;
  EXPECT_THROW(SurfaceRenderer(empty, SurfaceMaterials{1.5, 0.1, 0.5}), std::invalid_argument);
  EXPECT_THROW(SurfaceRenderer(empty, {}, {VerificationTarget{0, 0, 0, -1.0, 1.0, 0.0}}),
               std::invalid_argument);
  const SurfaceRenderer r(empty);
  HdrFrame f(8, 8, 10.0, 10.0);
  const EyePoint eye = north_eye();
  EXPECT_THROW(r.render(f, eye_basis(eye), eye, {Lux(NAN), CandelaPerM2(1.0), PerMetre(0.0)}),
               std::invalid_argument);
  EXPECT_THROW(r.render(f, eye_basis(eye), eye, {Lux(1.0), CandelaPerM2(1.0), PerMetre(0.0)}, 0),
               std::invalid_argument);
}

}  // namespace
}  // namespace caligo::raster
