// The verifier's acceptance: on the emulated hybrid display, in all four modes, the farthest
// seen edge light stands within one light spacing of the RVR set, and each light delivers the
// same illuminance whichever path drew it.
#include "caligo/emulator/verifier.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <unordered_map>

#include <gtest/gtest.h>

#include "caligo/calligraphic/projector.hpp"
#include "caligo/core/conditions.hpp"
#include "caligo/core/scene.hpp"
#include "caligo/core/threshold.hpp"
#include "caligo/core/view.hpp"
#include "caligo/raster/display.hpp"

namespace caligo::emulator {
namespace {

struct Case {
  double rvr_ft;
  double background_cd_m2;
};

class OnTheEmulatedDisplay : public ::testing::TestWithParam<Case> {};

TEST_P(OnTheEmulatedDisplay, EveryModeShowsTheRvrAndTheSameEnergies) {
  const Scene scene = default_scene();
  const IcaoThreshold icao;
  const raster::DisplayProfile display = raster::default_display();
  const HybridEmulator emu(scene, raster::display_channels(display, 3), display,
                           calligraphic::default_projector(), icao);
  ConditionInputs in;
  in.rvr = feet(GetParam().rvr_ft);
  in.background = CandelaPerM2(GetParam().background_cd_m2);
  const Conditions c = resolve_conditions(scene, icao, in);
  ASSERT_EQ(c.extinction.governing, GoverningLaw::allard);
  const EyePoint eye = eye_on_approach(scene.runway_ends[0], Metres(0.0));
  const Verification v = verify(emu, c, eye);
  ASSERT_EQ(v.modes.size(), 4u);
  for (const ModeVerification& m : v.modes) {
    SCOPED_TRACE(std::string(to_string(m.mode)));
    EXPECT_GT(m.lights_seen, 10);
    EXPECT_LE(std::fabs(m.rvr_seen_m - in.rvr.value()), v.edge_spacing_m);
    EXPECT_FALSE(m.beam_overrun);
  }
  EXPECT_EQ(v.modes[0].calligraphic_lights, 0);
  EXPECT_EQ(v.modes[1].raster_lights, 0);
  EXPECT_GT(v.modes[2].calligraphic_lights, 0);
  EXPECT_GT(v.modes[3].raster_lights, 0);
  EXPECT_GT(v.modes[3].calligraphic_lights, 0);
  // Mixed takes the scheduler's own paths (odd ids on the beam too), split holds odd ids raster.
  int odd_beam_mixed = 0, odd_beam_split = 0;
  for (const LightMeasurement& l : v.modes[2].lights) {
    odd_beam_mixed += l.id % 2 == 1 && l.path == DisplayPath::calligraphic;
  }
  for (const LightMeasurement& l : v.modes[3].lights) {
    odd_beam_split += l.id % 2 == 1 && l.path == DisplayPath::calligraphic;
  }
  EXPECT_GT(odd_beam_mixed, 5);
  EXPECT_EQ(odd_beam_split, 0);
  for (const ModeVerification& m : v.modes) EXPECT_EQ(m.lights_cut, 0) << to_string(m.mode);
  EXPECT_GE(v.compared, 10);
  EXPECT_LE(v.max_energy_error, 0.02);
  EXPECT_LE(v.mixed_max_energy_error, 0.02);
  EXPECT_LE(v.split_max_energy_error, 0.02);
  // The beam outdoes the raster where the raster clips: shown on lights that were there.
  EXPECT_GT(v.above_raster_ceiling, 0);
  EXPECT_EQ(v.beam_fell_short, 0);
  EXPECT_TRUE(v.beam_keeps_rising);
  // Every spot where the scene has its light, searched for on the composite.
  EXPECT_GT(v.spots_located, 50);
  EXPECT_LE(v.max_position_error_px, VerificationLimits{}.position_tolerance_px);
  EXPECT_TRUE(v.position_pass);
  EXPECT_TRUE(v.pass);
}

// The faintest raster lights by day (1 <= V_d < 3 over a 1000 cd/m² horizon), their excess light
// summed plainly over the whole of their splat's box (radius 4σ, no other light's box touching):
// what the eye receives, against what the path meant to deliver. Together they deliver it (no
// bias); one by one they scatter by up to about 1 % (the 8 fields' dither on an excess of a
// fraction of a code a pixel: −1.0, −0.2, +0.7, +0.7 % here), the review's "−1 %". Summed over
// only the pixels within 3σ of the light, the Gaussian's tail is missing (e^(-9/2) = 1.1 % of a
// continuous 2-D Gaussian, more on whole pixels).
TEST(OnTheEmulatedDisplay, FaintRasterLightsByDayDeliverTheirEnergy) {
  const Scene scene = default_scene();
  const IcaoThreshold icao;
  const raster::DisplayProfile display = raster::default_display();
  const HybridEmulator emu(scene, raster::display_channels(display, 3), display,
                           calligraphic::default_projector(), icao);
  const auto box_of = [](const DrawnLight& l) {
    const int x0 = static_cast<int>(std::floor(l.x_px)) - l.radius_px;
    const int y0 = static_cast<int>(std::floor(l.y_px)) - l.radius_px;
    return std::array<int, 3>{x0, y0, 2 * l.radius_px + 1};
  };
  int faint = 0;
  double whole_sum = 0.0, whole_intended = 0.0, disc_sum = 0.0, worst = 0.0;
  for (const double rvr_ft : {1200.0, 1800.0}) {
    ConditionInputs in;
    in.rvr = feet(rvr_ft);
    in.background = CandelaPerM2(1e3);
    const Conditions c = resolve_conditions(scene, icao, in);
    const EyePoint eye = eye_on_approach(scene.runway_ends[0], Metres(0.0));
    const EmulatedFrame f = emu.emulate(c, eye, DrawMode::raster);
    const ModeVerification v = verify_mode(f, icao);
    std::size_t at = 0;  // the channel's first light among the mode's measurements
    for (const ChannelEmulation& ch : f.channels) {
      for (std::size_t i = 0; i < ch.lights.size(); ++i) {
        const DrawnLight& l = ch.lights[i];
        const LightMeasurement& m = v.lights.at(at + i);
        if (l.path != DisplayPath::raster || l.clipped || !m.resolved ||
            m.display_visibility < 1.0 || m.display_visibility >= 3.0) {
          continue;
        }
        const auto [x0, y0, size] = box_of(l);
        bool alone = x0 >= 0 && y0 >= 0 && x0 + size <= ch.composite.width() &&
                     y0 + size <= ch.composite.height();
        for (std::size_t j = 0; alone && j < ch.lights.size(); ++j) {
          if (j == i) continue;
          const auto [u0, v0, s2] = box_of(ch.lights[j]);
          alone = !(u0 < x0 + size && x0 < u0 + s2 && v0 < y0 + size && y0 < v0 + s2);
        }
        if (!alone) continue;
        double sum = 0.0, disc = 0.0;
        for (int y = y0; y < y0 + size; ++y) {
          for (int x = x0; x < x0 + size; ++x) {
            const double e = (static_cast<double>(ch.composite.at(x, y)) - ch.dark.at(x, y)) *
                             ch.composite.pixel_solid_angle(x, y).value();
            sum += e;
            if (std::hypot(x + 0.5 - l.x_px, y + 0.5 - l.y_px) <= 3.0 * l.sigma_px) disc += e;
          }
        }
        ++faint;
        worst = std::max(worst, std::fabs(sum / l.target_lx - 1.0));
        whole_sum += sum, whole_intended += l.target_lx, disc_sum += disc;
      }
      at += ch.lights.size();
    }
  }
  ASSERT_GT(faint, 3);
  const double whole = whole_sum / whole_intended - 1.0, in_disc = disc_sum / whole_intended - 1.0;
  std::printf(
      "%d faint raster lights by day: whole box %+.2f %% (worst light %.2f %%), "
      "3-sigma disc %+.2f %%\n",
      faint, 100.0 * whole, 100.0 * worst, 100.0 * in_disc);
  EXPECT_LE(std::fabs(whole), 0.005);  // no bias: the lights together deliver their energy
  EXPECT_LE(worst, 0.015);             // each within the dither's scatter of 8 fields
  EXPECT_LT(in_disc, -0.005);
}

// A projector that does not draw as the host's model of it says must fail the check: the
// emulated beam is the physical projector's, the host and the firmware run the model.
struct OffItsModel {
  const Scene scene = default_scene();
  const IcaoThreshold icao;
  const raster::DisplayProfile display = raster::default_display();
  Conditions conditions;
  EyePoint eye;
  OffItsModel() {
    ConditionInputs in;
    in.rvr = feet(1200.0);
    in.background = kDefaultNightBackground;
    conditions = resolve_conditions(scene, icao, in);
    eye = eye_on_approach(scene.runway_ends[0], Metres(0.0));
  }
  Verification verify_with(std::optional<calligraphic::CalligraphicProjector> physical) const {
    EmulatorOptions o;
    o.physical_projector = std::move(physical);
    const HybridEmulator emu(scene, raster::display_channels(display, 1), display,
                             calligraphic::default_projector(), icao, o);
    return verify(emu, conditions, eye);
  }
};

// Its deflection 1/1000 of full scale off in x (0.96 px on a 1920 px channel): the beam's spots
// are found that far from their lights, the position check fails and with it the verification;
// the energies still agree (the energy is fitted where the spot landed). The model itself
// passes.
TEST(OffItsModel, AMiscalibratedDeflectionFailsTheCheck) {
  const OffItsModel c;
  const Verification good = c.verify_with(std::nullopt);
  EXPECT_TRUE(good.position_pass);
  EXPECT_TRUE(good.pass);
  calligraphic::CalligraphicProjector off = calligraphic::default_projector();
  off.offset_x = 1e-3;
  const Verification bad = c.verify_with(off);
  EXPECT_GT(bad.spots_located, 20);
  EXPECT_NEAR(bad.max_position_error_px, 0.96, 0.2);
  EXPECT_FALSE(bad.position_pass);
  EXPECT_FALSE(bad.pass);
  EXPECT_LE(bad.max_energy_error, 0.02);
  std::printf("deflection off by 1e-3: %d spots located, worst %.3f px (model: %.3f px)\n",
              bad.spots_located, bad.max_position_error_px, good.max_position_error_px);
}

// A scanner that rings past the firmware's settle time (20 % overshoot, 2 µs decay, 1.5 µs
// settle): dwells begin before the beam is still and their energy spreads along its path — less
// of it where the light is, and the raster and beam energies no longer agree. A scanner that
// settles well inside the settle time (0.1 µs decay) draws as the ideal one.
TEST(OffItsModel, AnUnderSettledScannerFailsTheCheck) {
  const OffItsModel c;
  calligraphic::CalligraphicProjector settled = calligraphic::default_projector();
  settled.step_response = {0.2, 300e3, 0.1e-6};
  const Verification fine = c.verify_with(settled);
  EXPECT_TRUE(fine.pass);
  EXPECT_LE(fine.max_energy_error, 0.02);
  calligraphic::CalligraphicProjector ringing = calligraphic::default_projector();
  ringing.step_response = {0.2, 300e3, 2e-6};
  const Verification bad = c.verify_with(ringing);
  EXPECT_GT(bad.max_energy_error, 0.02);
  EXPECT_FALSE(bad.energy_pass);
  EXPECT_FALSE(bad.pass);
  std::printf(
      "ringing scanner: worst energy error %.2f %% (settled: %.2f %%), worst position "
      "%.3f px\n",
      100.0 * bad.max_energy_error, 100.0 * fine.max_energy_error, bad.max_position_error_px);
}

// A light that moves from the beam to the raster path keeps what it delivers, measured on the
// emulated display: a projector that takes 8 points a field sheds the rest of its lights back
// to the video in the same frame; each shed light, measured in that frame, against the same
// light measured where a projector with room for every light drew it on the beam. Within 2 %
// for every light within both paths' ceilings; beyond the raster ceiling the raster delivers
// less (clipped), never more.
TEST(OnTheEmulatedDisplay, AShedLightKeepsWhatItDelivers) {
  const Scene scene = default_scene();
  const IcaoThreshold icao;
  const raster::DisplayProfile display = raster::default_display();
  calligraphic::CalligraphicProjector tight = calligraphic::default_projector();
  tight.max_points = 8;
  const HybridEmulator roomy(scene, raster::display_channels(display, 1), display,
                             calligraphic::default_projector(), icao);
  const HybridEmulator shedding(scene, raster::display_channels(display, 1), display, tight, icao);
  ConditionInputs in;
  in.rvr = feet(1200.0);
  in.background = kDefaultNightBackground;
  const Conditions c = resolve_conditions(scene, icao, in);
  const EyePoint eye = eye_on_approach(scene.runway_ends[0], Metres(0.0));
  const ModeVerification beam = verify_mode(roomy.emulate(c, eye, DrawMode::mixed), icao);
  const ModeVerification shed = verify_mode(shedding.emulate(c, eye, DrawMode::mixed), icao);
  std::unordered_map<std::uint32_t, const LightMeasurement*> on_beam;
  for (const LightMeasurement& m : beam.lights) {
    if (m.path == DisplayPath::calligraphic) on_beam[m.id] = &m;
  }
  int compared = 0, clipped = 0;
  double worst = 0.0;
  for (const LightMeasurement& m : shed.lights) {
    const auto it = on_beam.find(m.id);
    if (m.path != DisplayPath::raster || it == on_beam.end()) continue;
    const LightMeasurement& b = *it->second;
    if (!m.resolved || !b.resolved || m.visibility < 1.0) continue;
    if (m.clipped) {
      ++clipped;
      EXPECT_LE(m.delivered_lx, b.delivered_lx * 1.02) << m.id;
      continue;
    }
    ++compared;
    worst = std::max(worst, std::fabs(m.delivered_lx - b.delivered_lx) / b.delivered_lx);
  }
  EXPECT_GT(shed.shed_to_raster, 50);
  EXPECT_GT(compared, 20);
  EXPECT_LE(worst, 0.02) << compared << " lights compared";
  std::printf("shed lights compared %d (clipped %d): worst %.3f %%\n", compared, clipped,
              100.0 * worst);
}

INSTANTIATE_TEST_SUITE_P(RvrDayNight, OnTheEmulatedDisplay,
                         ::testing::Values(Case{700, 1e-3}, Case{1200, 1e-3}, Case{1800, 1e-3},
                                           Case{2400, 1e-3}, Case{700, 1e3}, Case{1200, 1e3},
                                           Case{1800, 1e3}, Case{2400, 1e3}),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           return std::to_string(static_cast<int>(i.param.rvr_ft)) + "ft_" +
                                  (i.param.background_cd_m2 < 1.0 ? "night" : "day");
                         });

}  // namespace
}  // namespace caligo::emulator
