#include "caligo/host/timeline.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace caligo::host {
namespace {

RunwayEnd runway_28() {
  RunwayEnd e;
  e.designator = "28";
  e.threshold_east_m = 1000.0, e.threshold_north_m = -200.0, e.elevation_m = 400.0;
  e.heading_deg = 280.0;
  e.length = Metres(3000.0), e.width = Metres(45.0);
  return e;
}

// On the glide path the eye's height over the threshold is (aim - x) tan γ at x = -from + v t
// (a 3° path from 3 km: 173.2 m at the start); it touches down where that reaches the cockpit
// height and then rolls v² / 2a to a stop.
TEST(Trajectory, ApproachFollowsTheGlidePathToTouchdownAndStops) {
  const RunwayEnd end = runway_28();
  ApproachPath p;  // 3 km, 3°, 70 m/s, 2 m/s²
  const Trajectory t = Trajectory::approach(end, p);
  const double tan3 = std::tan(3.0 * kPi / 180.0);
  const EyePoint e0 = t.at(0.0);
  EXPECT_NEAR(e0.up_m - 400.0, (3000.0 + 304.8) * tan3, 1e-9);
  EXPECT_NEAR(e0.pitch_deg, -3.0, 1e-12);
  // 3 km before the threshold on heading 280: east = 1000 - 3000 sin 280°.
  EXPECT_NEAR(e0.east_m, 1000.0 - 3000.0 * std::sin(280.0 * kPi / 180.0), 1e-9);
  const EyePoint e10 = t.at(10.0);
  EXPECT_NEAR(e10.up_m - 400.0, (3000.0 - 700.0 + 304.8) * tan3, 1e-9);
  const double x_td = 304.8 - 5.0 / tan3;
  EXPECT_NEAR(t.touchdown_s(), (x_td + 3000.0) / 70.0, 1e-12);
  EXPECT_NEAR(t.at(t.touchdown_s()).up_m - 400.0, 5.0, 1e-9);
  EXPECT_NEAR(t.duration_s(), t.touchdown_s() + 35.0, 1e-12);
  const EyePoint stop = t.at(t.duration_s() + 100.0);
  const double rolled = std::hypot(stop.east_m - t.at(t.touchdown_s()).east_m,
                                   stop.north_m - t.at(t.touchdown_s()).north_m);
  EXPECT_NEAR(rolled, 70.0 * 70.0 / (2.0 * 2.0), 1e-6);
  EXPECT_EQ(stop.pitch_deg, 0.0);
}

TEST(Trajectory, CsvInterpolatesAndHeadingTakesTheShortWay) {
  const Trajectory t = Trajectory::parse_csv(
      "t_s,east_m,north_m,up_m,heading_deg,pitch_deg,roll_deg\n"
      "0,0,0,100,350,-3,0\n"
      "2,20,40,80,10,-1,4\n",
      "traj.csv");
  const EyePoint e = t.at(1.0);
  EXPECT_DOUBLE_EQ(e.east_m, 10.0);
  EXPECT_DOUBLE_EQ(e.north_m, 20.0);
  EXPECT_DOUBLE_EQ(e.up_m, 90.0);
  EXPECT_NEAR(e.heading_deg, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(e.pitch_deg, -2.0);
  EXPECT_DOUBLE_EQ(e.roll_deg, 2.0);
  EXPECT_DOUBLE_EQ(t.duration_s(), 2.0);
  EXPECT_DOUBLE_EQ(t.at(5.0).east_m, 20.0);
}

void expect_error(const std::string& text, const std::string& want) {
  try {
    (void)Trajectory::parse_csv(text, "traj.csv");
    ADD_FAILURE() << "accepted: " << text;
  } catch (const TimelineError& e) {
    EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
  }
}

TEST(Trajectory, BadCsvNamesFileAndLine) {
  const std::string h = "t_s,east_m,north_m,up_m,heading_deg,pitch_deg,roll_deg\n";
  expect_error("time,x\n", "traj.csv:1: the header must be");
  expect_error(h + "0,0,0,1,0,0\n", "traj.csv:2: expected 7 values");
  expect_error(h + "0,0,0,1,0,0,0\n0,1,1,1,0,0,0\n", "traj.csv:3: t_s must increase");
  expect_error(h + "0,nan,0,1,0,0,0\n", "traj.csv:2: 'nan' is not a finite number");
  expect_error(h + "0,0,0,1,0,95,0\n", "traj.csv:2: pitch_deg");
  expect_error(h, "no trajectory samples");
}

TEST(ConditionTimeline, InterpolatesRvrAndHoldsSteps) {
  const ConditionTimeline c = ConditionTimeline::parse(
      "duration = \"30s\"\n"
      "[[keyframe]]\nt = \"0s\"\nrvr = \"600m\"\nstep = 5\n"
      "[[keyframe]]\nt = \"10s\"\nstep = 3\n"
      "[[keyframe]]\nt = \"20s\"\nrvr = \"200m\"\nbackground = \"2fL\"\n",
      "t.toml");
  EXPECT_DOUBLE_EQ(*c.duration_s, 30.0);
  EXPECT_DOUBLE_EQ(*c.rvr_m(0.0), 600.0);
  EXPECT_DOUBLE_EQ(*c.rvr_m(5.0), 500.0);  // between the keyframes that give an RVR
  EXPECT_DOUBLE_EQ(*c.rvr_m(25.0), 200.0);
  EXPECT_EQ(*c.light_step(9.9), 5);
  EXPECT_EQ(*c.light_step(10.0), 3);
  EXPECT_NEAR(*c.background_cd_m2(0.0), 2.0 * 3.4262591, 1e-6);  // held before its keyframe
}

TEST(ConditionTimeline, BadFilesNameTheLine) {
  const auto error = [](const std::string& text) {
    try {
      (void)ConditionTimeline::parse(text, "t.toml");
    } catch (const TimelineError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(error("[[keyframe]]\nrvr = \"300m\"\n").find("t.toml:1: a keyframe needs t"),
            std::string::npos);
  EXPECT_NE(error("[[keyframe]]\nt = \"0s\"\nrvr = 300\n").find("t.toml:3: rvr must be a string"),
            std::string::npos);
  EXPECT_NE(error("[[keyframe]]\nt = \"0s\"\nfog = \"1m\"\n").find("unknown keyframe key 'fog'"),
            std::string::npos);
  EXPECT_NE(error("[[keyframe]]\nt = \"5s\"\n[[keyframe]]\nt = \"1s\"\n").find("increasing t"),
            std::string::npos);
  EXPECT_NE(error("[[keyframe]]\nt = \"0s\"\nstep = 9\n").find("step must be 1..5"),
            std::string::npos);
  EXPECT_NE(error("duration = \n").find("t.toml:1:"), std::string::npos);
}

}  // namespace
// A fast approach on the default 3000 m runway: 120 m/s at 2 m/s2 would roll 3.6 km, past the
// end; the eye brakes harder and stops 100 m before it, on the centreline.
TEST(Trajectory, TheRollOutStopsOnTheRunway) {
  const Scene scene = default_scene();
  const RunwayEnd& end = scene.runway_ends[0];
  ApproachPath fast;
  fast.from_m = 1200.0, fast.speed_m_s = 120.0;
  const Trajectory t = Trajectory::approach(end, fast);
  const EyePoint stop = t.at(t.duration_s() + 10.0);
  const double h = end.heading_deg * kPi / 180.0;
  const double along = (stop.east_m - end.threshold_east_m) * std::sin(h) +
                       (stop.north_m - end.threshold_north_m) * std::cos(h);
  EXPECT_NEAR(along, end.length.value() - 100.0, 1e-6);
  // Slower, the set deceleration holds: 70 m/s, 2 m/s2 stop 1225 m past touchdown.
  const Trajectory slow = Trajectory::approach(end, ApproachPath{});
  const double x_td = kAimingPointM - 5.0 / std::tan(3.0 * kPi / 180.0);
  const EyePoint s = slow.at(slow.duration_s() + 10.0);
  const double slow_along = (s.east_m - end.threshold_east_m) * std::sin(h) +
                            (s.north_m - end.threshold_north_m) * std::cos(h);
  EXPECT_NEAR(slow_along, x_td + 70.0 * 70.0 / (2.0 * 2.0), 1e-6);
}

}  // namespace caligo::host
