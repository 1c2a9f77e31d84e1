#include "caligo/calligraphic/display_list.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "caligo/raster/display.hpp"
#include "caligo/raster/framebuffer.hpp"
#include "caligo/raster/light_target.hpp"

namespace caligo::calligraphic {
namespace {

Channel small_channel() {
  Channel c;
  c.width_px = 1920, c.height_px = 1080;
  return c;
}

std::vector<ScheduledLight> random_lights(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> ux(0.0f, 1919.0f), uy(0.0f, 1079.0f);
  std::uniform_real_distribution<float> v(1.0f, 200.0f);
  std::vector<ScheduledLight> lights(n);
  for (int i = 0; i < n; ++i) {
    ScheduledLight& l = lights[i];
    l = {};
    l.id = static_cast<std::uint32_t>(1000 + i);
    l.path = DisplayPath::calligraphic;
    l.screen_x_px = ux(rng), l.screen_y_px = uy(rng);
    l.visibility_ratio = v(rng);
    l.angular_size_arcmin = 1.0f;
  }
  return lights;
}

// The acceptance check: a field with more lights than fit is never over budget, and the lights
// given back to raster are the least significant ones (every shed light has a lower V than every
// kept one).
TEST(DisplayList, OverfullFieldFitsItsBudgetAndShedsTheLeastSignificant) {
  const CalligraphicProjector proj = default_projector();
  const IcaoThreshold icao;
  const DisplayListBuilder builder(proj, icao);
  for (int n : {100, 600, 2000}) {
    const auto lights = random_lights(n, static_cast<unsigned>(n));
    const std::vector<double> bg(lights.size(), 0.05);
    const Field f = builder.build(small_channel(), lights, bg);
    EXPECT_LE(f.used_s, f.budget_s) << n;
    EXPECT_EQ(f.points.size() + f.shed_to_raster.size(), lights.size());
    EXPECT_NEAR(f.used_s, f.slew_s + f.settle_s + f.dwell_s, 1e-15);
    std::set<std::uint32_t> shed(f.shed_to_raster.begin(), f.shed_to_raster.end());
    double lowest_kept = 1e30, highest_shed = 0.0;
    for (const ScheduledLight& l : lights) {
      if (shed.count(l.id)) {
        highest_shed = std::max(highest_shed, static_cast<double>(l.visibility_ratio));
      } else {
        lowest_kept = std::min(lowest_kept, static_cast<double>(l.visibility_ratio));
      }
    }
    if (!shed.empty()) {
      EXPECT_LE(highest_shed, lowest_kept) << n;
    }
    if (n == 2000) {
      EXPECT_GT(shed.size(), 0u);  // 2000 points cannot fit 2.5 ms
    }
    if (n == 100) {
      EXPECT_EQ(shed.size(), 0u);
    }
    // The timing adds up point by point.
    double slew = 0.0;
    for (const FieldPoint& p : f.points) slew += p.slew_s;
    if (!f.points.empty()) {
      const FieldPoint& last = f.points.back();
      slew += proj.slew_time(std::hypot(last.deflection.x, last.deflection.y));
    }
    EXPECT_NEAR(slew, f.slew_s, 1e-12);
  }
}

TEST(DisplayList, PointCountLimitAndDeterminism) {
  CalligraphicProjector proj = default_projector();
  proj.max_points = 50;
  proj.field_budget_s = 0.05;
  const FaaThreshold faa;
  const DisplayListBuilder builder(proj, faa);
  const auto lights = random_lights(80, 4);
  const std::vector<double> bg(lights.size(), 1.0);
  const Field a = builder.build(small_channel(), lights, bg);
  const Field b = builder.build(small_channel(), lights, bg);
  EXPECT_EQ(a.points.size(), 50u);
  EXPECT_EQ(a.shed_to_raster.size(), 30u);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].light_id, b.points[i].light_id);
    EXPECT_EQ(a.points[i].code, b.points[i].code);
  }
  // The previous field seeds the order (its shed lights come after its points): the same lights
  // are kept and the order is as good, within a few per cent.
  const Field c = builder.build(small_channel(), lights, bg, &a);
  EXPECT_EQ(c.shed_to_raster, a.shed_to_raster);
  EXPECT_LE(c.slew_s, a.slew_s * 1.05);
}

TEST(DisplayList, RefusesBadInput) {
  const CalligraphicProjector proj = default_projector();
  const IcaoThreshold icao;
  const DisplayListBuilder builder(proj, icao);
  auto lights = random_lights(3, 1);
  std::vector<double> bg(3, 0.1);
  EXPECT_THROW((void)builder.build(small_channel(), lights, std::vector<double>(2, 0.1)),
               std::invalid_argument);
  bg[1] = 0.0;
  EXPECT_THROW((void)builder.build(small_channel(), lights, bg), std::invalid_argument);
  bg[1] = 0.1;
  lights[2].screen_x_px = NAN;
  EXPECT_THROW((void)builder.build(small_channel(), lights, bg), std::invalid_argument);
}

// Interchangeability at the model level: for a light within both ceilings — where g is the
// identity on both paths (V up to the knee, and the knee within half of each ceiling) — the
// energy the calligraphic code delivers equals the illuminance the raster profile delivers within
// 1 %. Above the knee each path compresses toward its own ceiling, by design.
TEST(DisplayList, CalligraphicEnergyEqualsTheRasterSplat) {
  const CalligraphicProjector proj = default_projector();
  const IcaoThreshold icao;
  const DisplayListBuilder builder(proj, icao);
  const raster::DisplayProfile d = raster::default_display();
  raster::HdrFrame frame(d.width_px, d.height_px, d.horizontal_fov_deg, d.vertical_fov_deg());
  const raster::ProfileSet profiles(frame);
  int checked = 0;
  for (double b : {0.02, 0.1, 0.5, 2.0, 8.0, 12.0}) {
    for (double v : {1.0, 1.3, 1.7, 2.2, 3.0, 3.9}) {
      const raster::RasterLightTarget r =
          raster::raster_light_target(v, arc_minutes(2.0), CandelaPerM2(b), icao, profiles, d.eotf);
      if (r.ceiling < 2.0 * v) continue;  // g is the identity on the raster path up to C / 2
      // What the raster splat delivers, measured on the frame.
      frame.fill(CandelaPerM2(b));
      const Lux landed = raster::splat(frame, d.width_px / 2 + 0.5, d.height_px / 2 + 0.5,
                                       r.illuminance, *r.profile);
      const DisplayListBuilder::Target t = builder.target(v, CandelaPerM2(b));
      ASSERT_FALSE(t.clipped);
      ASSERT_EQ(t.display_visibility, v);
      ASSERT_EQ(r.visibility, v);
      EXPECT_NEAR(t.delivered_lx / landed.value(), 1.0, 0.01) << "B " << b << " V " << v;
      ++checked;
    }
  }
  EXPECT_GE(checked, 15);
}

}  // namespace
}  // namespace caligo::calligraphic

#include "caligo/firmware/beam_sequencer.hpp"

namespace caligo::calligraphic {
namespace {

// What the firmware's beam sequencer runs for a field is what the host planned: the same energy
// per point (the protocol's realisation rule on the same levels and quanta), the same slew,
// settle and dwell, the same field time (to the nanosecond rounding of each command).
TEST(DisplayList, FirmwareRunsTheFieldTheHostPlanned) {
  const CalligraphicProjector proj = default_projector();
  const IcaoThreshold icao;
  const DisplayListBuilder builder(proj, icao);
  const auto lights = random_lights(300, 77);
  const std::vector<double> bg(lights.size(), 0.05);
  const Field f = builder.build(small_channel(), lights, bg);
  ASSERT_GT(f.points.size(), 100u);
  std::vector<protocol::WirePoint> wire;
  for (const FieldPoint& p : f.points) wire.push_back({p.dac_x, p.dac_y, p.code, false});
  firmware::BeamSequencer seq(firmware::BeamModel{}, 4000);
  const auto cmds = seq.sequence(wire, static_cast<std::uint32_t>(proj.field_budget_s * 1e9));
  ASSERT_EQ(cmds.size(), f.points.size() + 1);  // and the return to park
  EXPECT_FALSE(seq.overrun());
  for (std::size_t i = 0; i < f.points.size(); ++i) {
    EXPECT_TRUE(cmds[i].lit);
    EXPECT_EQ(cmds[i].current_level, f.points[i].beam.current_level) << i;
    EXPECT_NEAR(cmds[i].energy_lx / f.points[i].delivered_lx, 1.0, 1e-12) << i;
    // The DAC rounding moves a point by at most half a code: slew within a nanosecond or two.
    EXPECT_NEAR(cmds[i].slew_ns * 1e-9, f.points[i].slew_s, 3e-9) << i;
  }
  EXPECT_NEAR(seq.used_ns() * 1e-9, f.used_s, 2e-9 * static_cast<double>(cmds.size()));
  // A list longer than the budget is cut, and the cut is reported.
  std::vector<protocol::WirePoint> many(3000, protocol::WirePoint{30000, -30000, 60000, false});
  for (std::size_t i = 0; i < many.size(); i += 2) many[i].x = -30000;
  const auto cut = seq.sequence(many, 2500000);
  EXPECT_TRUE(seq.overrun());
  EXPECT_LE(seq.used_ns(), 2500000u);
  EXPECT_EQ(cut.size() - 1 + seq.not_run(), many.size());
}

}  // namespace
}  // namespace caligo::calligraphic
