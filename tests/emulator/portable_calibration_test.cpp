// Portable calibration through the whole hybrid display: two display profiles — the default, and
// one with a raised black, another gamma, a brighter peak, other primaries and its own projector —
// give the verifier the same results: the same lights seen, the same RVR seen and farthest light
// of each kind, and — below the knee of g, where V_d = V on every display — each light the same
// delivered visibility (against each display's own displayed background), for the visible lights.
// Above the knee each display compresses toward its own ceiling, which is where two displays may
// rightly differ.
#include <cmath>
#include <string>
#include <unordered_map>

#include <gtest/gtest.h>

#include "caligo/calligraphic/projector.hpp"
#include "caligo/core/conditions.hpp"
#include "caligo/core/display_mapping.hpp"
#include "caligo/core/scene.hpp"
#include "caligo/core/threshold.hpp"
#include "caligo/core/toml_reader.hpp"
#include "caligo/emulator/verifier.hpp"
#include "caligo/raster/display.hpp"

namespace caligo::emulator {
namespace {

struct Case {
  double rvr_ft;
  double background_cd_m2;
};

class PortableCalibration : public ::testing::TestWithParam<Case> {};

TEST_P(PortableCalibration, TwoDisplaysGiveTheSameVerdicts) {
  const std::string path = std::string(CALIGO_TEST_DATA_DIR) + "/hybrid_raised_black.toml";
  const raster::DisplayProfile other = raster::load_display(path);
  const auto other_projector = calligraphic::parse_projector(
      toml_support::read_text_file<calligraphic::ProjectorError>(path, "display file"), path);
  ASSERT_TRUE(other_projector.has_value());
  const raster::DisplayProfile def = raster::default_display();
  ASSERT_NE(other.eotf.black().value(), def.eotf.black().value());

  const Scene scene = default_scene();
  const IcaoThreshold icao;
  ConditionInputs in;
  in.rvr = feet(GetParam().rvr_ft);
  in.background = CandelaPerM2(GetParam().background_cd_m2);
  const Conditions c = resolve_conditions(scene, icao, in);
  const EyePoint eye = eye_on_approach(scene.runway_ends[0], Metres(0.0));
  const HybridEmulator a(scene, raster::display_channels(def, 1), def,
                         calligraphic::default_projector(), icao);
  const HybridEmulator b(scene, raster::display_channels(other, 1), other, *other_projector, icao);
  const Verification va = verify(a, c, eye);
  const Verification vb = verify(b, c, eye);
  EXPECT_TRUE(va.pass);
  EXPECT_TRUE(vb.pass);
  int compared = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    SCOPED_TRACE(std::string(to_string(va.modes[k].mode)));
    EXPECT_EQ(va.modes[k].rvr_seen_m, vb.modes[k].rvr_seen_m);
    EXPECT_EQ(va.modes[k].farthest_seen_m, vb.modes[k].farthest_seen_m);
    std::unordered_map<std::uint32_t, const LightMeasurement*> by_id;
    for (const LightMeasurement& m : vb.modes[k].lights) by_id[m.id] = &m;
    for (const LightMeasurement& m : va.modes[k].lights) {
      const auto it = by_id.find(m.id);
      ASSERT_NE(it, by_id.end()) << "light " << m.id << " drawn on one display only";
      const LightMeasurement& n = *it->second;
      if (!m.resolved || !n.resolved) continue;
      // Seen on both or on neither, but for lights within the measurement's 2 % of threshold.
      if (std::fabs(m.display_visibility - 1.0) > 0.02) {
        EXPECT_EQ(m.seen, n.seen) << "light " << m.id << ", V_d " << m.display_visibility;
      }
      if (m.visibility < 1.0 || m.visibility > kDefaultVisibilityKnee || m.clipped || n.clipped) {
        continue;
      }
      EXPECT_NEAR(n.display_visibility / m.display_visibility, 1.0, 0.02)
          << "light " << m.id << " V " << m.visibility << " V_d " << m.display_visibility << " / "
          << n.display_visibility << " B_d " << m.background_cd_m2 << " / " << n.background_cd_m2
          << " group " << m.group << " range " << m.range_m;
      ++compared;
    }
  }
  EXPECT_GE(compared, 20);  // over the three modes
}

INSTANTIATE_TEST_SUITE_P(NightAndDay, PortableCalibration,
                         ::testing::Values(Case{1200, 1e-3}, Case{1800, 1e3}),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           return std::to_string(static_cast<int>(i.param.rvr_ft)) + "ft_" +
                                  (i.param.background_cd_m2 < 1.0 ? "night" : "day");
                         });

}  // namespace
}  // namespace caligo::emulator
