// The core results (core/result.hpp, schedule_results.hpp, instrument_results.hpp) against the
// values they report, computed here from their sources.
#include <cmath>
#include <numbers>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "caligo/core/conditions.hpp"
#include "caligo/core/instrument_results.hpp"
#include "caligo/core/result.hpp"
#include "caligo/core/schedule_results.hpp"
#include "caligo/core/scheduler.hpp"

namespace caligo {
namespace {

TEST(ResultText, FlattensNestedKeysWithDotsAlignedOnTheLongest) {
  const Result r = {{"a", 1}, {"b", {{"c", "x"}, {"d", 2.5}}}, {"e", {1, 2}}, {"f", nullptr}};
  EXPECT_EQ(result_text(r), "a    1\nb.c  x\nb.d  2.5\ne    [1,2]\nf    null\n");
}

TEST(ThresholdResult, TheLuminanceOfADiscIsItsThresholdOverItsSolidAngleAboveTheBackground) {
  const IcaoThreshold icao;
  const CandelaPerM2 b(8.0);
  const Result r = threshold_result(icao, b, 5.0);
  const double et = icao.threshold(b, arc_minutes(5.0)).value();
  // A disc of angular diameter θ subtends 2π(1 − cos(θ/2)) sr (π θ²/4 for a small one: within
  // 1e-7 at 5').
  const double theta = 5.0 / 60.0 * std::numbers::pi / 180.0;
  const double omega = 2.0 * std::numbers::pi * (1.0 - std::cos(theta / 2.0));
  EXPECT_EQ(r["model"], std::string(icao.name()));
  EXPECT_DOUBLE_EQ(r["threshold_lx"].get<double>(), et);
  EXPECT_NEAR(r["solid_angle_sr"].get<double>() / omega, 1.0, 1e-7);
  EXPECT_NEAR(r["threshold_luminance_cd_m2"].get<double>(), et / omega + 8.0, 1e-6 * et / omega);
  // Without a size: a point source, no luminance.
  const Result point = threshold_result(icao, b);
  EXPECT_FALSE(point.contains("solid_angle_sr"));
  EXPECT_DOUBLE_EQ(point["threshold_lx"].get<double>(), icao.threshold(b).value());
}

TEST(RvrTableText, OneLineARowAndADashWhereNoAtmosphereGivesTheRvr) {
  const Result rows = {{{"category", "CAT I"},
                        {"rvr_ft", 1800.0},
                        {"rvr_m", 548.64},
                        {"lighting", "night"},
                        {"background_cd_m2", 0.001},
                        {"sigma_per_m", 0.0123},
                        {"mor_m", 243.5},
                        {"governing", "allard"}},
                       {{"category", "CAT IIIc"},
                        {"rvr_ft", 0.0},
                        {"rvr_m", 0.0},
                        {"lighting", "day"},
                        {"background_cd_m2", 1000.0},
                        {"sigma_per_m", nullptr},
                        {"mor_m", nullptr},
                        {"governing", "unreachable"}}};
  const std::string text = rvr_table_text(rows, "icao", Candela(10000.0), 5, Result());
  std::istringstream in(text);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 4u);  // the heading, the column names, two rows
  EXPECT_EQ(lines[0], "RVR inverse: threshold icao, lights 10000 cd (step 5)");
  EXPECT_NE(lines[2].find("CAT I "), std::string::npos);
  EXPECT_NE(lines[2].find("0.0123"), std::string::npos);
  EXPECT_NE(lines[3].find(" - "), std::string::npos);
  EXPECT_NE(lines[3].find("unreachable"), std::string::npos);
}

TEST(ScheduleResult, CountsAndListsAreTheSchedulesOwn) {
  const Scene scene = default_scene();
  const IcaoThreshold icao;
  ConditionInputs in;
  in.rvr = feet(1200.0);
  const Conditions c = resolve_conditions(scene, icao, in);
  const std::vector<Channel> channels = side_by_side_channels(3);
  const LightpointScheduler scheduler(scene, channels);
  const FrameSchedule frame =
      scheduler.schedule(c.frame(eye_on_approach(scene.runway_ends[0], Metres(300.0))));
  const Result r = schedule_result(frame, channels, 0.5);
  EXPECT_EQ(r["lights_total"], static_cast<int>(scene.lights.size()));
  EXPECT_EQ(r["visible"], frame.counts.visible);
  EXPECT_EQ(r["raster"], frame.counts.raster);
  EXPECT_EQ(r["calligraphic"], frame.counts.calligraphic);
  EXPECT_DOUBLE_EQ(r["draw_visibility_ratio"].get<double>(), 0.5);
  ASSERT_EQ(r["channels"].size(), 3u);
  std::size_t drawn = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(r["channels"][k]["name"], channels[k].name);
    EXPECT_EQ(r["channels"][k]["raster"], frame.channels[k].raster.size());
    EXPECT_EQ(r["channels"][k]["calligraphic"], frame.channels[k].calligraphic.size());
    drawn += frame.channels[k].raster.size() + frame.channels[k].calligraphic.size();
  }
  ASSERT_GT(drawn, 50u);
  // The dump: every light drawn once, in id order, with its own path and range.
  const Result lights = scheduled_lights_result(frame);
  ASSERT_EQ(lights.size(), drawn);
  std::set<std::uint32_t> ids;
  for (std::size_t i = 1; i < lights.size(); ++i) {
    EXPECT_LT(lights[i - 1]["id"].get<std::uint32_t>(), lights[i]["id"].get<std::uint32_t>());
  }
  const ScheduledLight& first = frame.channels[1].calligraphic.empty()
                                    ? frame.channels[1].raster.front()
                                    : frame.channels[1].calligraphic.front();
  for (const Result& l : lights) {
    if (l["id"] != first.id) continue;
    EXPECT_DOUBLE_EQ(l["range_m"].get<double>(), first.range_m);
    EXPECT_EQ(l["path"], std::string(to_string(first.path)));
    EXPECT_EQ(l["channel"], first.channel);
  }
}

}  // namespace
}  // namespace caligo
