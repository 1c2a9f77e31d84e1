#include "caligo/core/approach.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "caligo/core/atmosphere.hpp"
#include "caligo/core/threshold.hpp"

namespace caligo {
namespace {

RunwayEnd north_runway() {
  RunwayEnd e;
  e.designator = "36";
  e.threshold_east_m = 100.0, e.threshold_north_m = -200.0, e.elevation_m = 12.0;
  e.heading_deg = 0.0;
  e.length = Metres(3000.0), e.width = Metres(45.0);
  return e;
}

// Level body: the offsets add as they are. Wheels 30 m up, antenna on the wheels: the antenna
// 30 m up on the 3° path through 304.8 m, the eye 10 m ahead and 5 m above it.
TEST(Approach, LevelBodyPlacesTheEyeByItsOffsets) {
  AircraftGeometry a;
  a.eye = {10.0, 5.0};
  a.glide_slope_antenna = {0.0, 0.0};
  a.approach_pitch_deg = 0.0;
  a.cutoff_deg = 15.0;
  const ApproachPosition p = approach_position(north_runway(), a, Metres(30.0));
  const double antenna_along = 304.8 - 30.0 / std::tan(3.0 * kDeg);
  EXPECT_NEAR(p.antenna_along_m, antenna_along, 1e-9);
  EXPECT_NEAR(p.eye_along_m, antenna_along + 10.0, 1e-9);
  EXPECT_NEAR(p.eye_height_m, 35.0, 1e-12);
  EXPECT_NEAR(p.near_ahead_m, 35.0 / std::tan(15.0 * kDeg), 1e-9);
  EXPECT_NEAR(p.eye.north_m, -200.0 + antenna_along + 10.0, 1e-9);
  EXPECT_NEAR(p.eye.up_m, 12.0 + 35.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.eye.east_m, 100.0);
}

// Nose up 3°: the eye (16.5 forward, 4.9 up) rises by 16.5 sin 3° + 4.9 cos 3° and moves
// forward by 16.5 cos 3° − 4.9 sin 3°; the antenna likewise; the cut-off line 20° − 3° down.
TEST(Approach, PitchTurnsTheOffsets) {
  AircraftGeometry a;
  a.approach_pitch_deg = 3.0;
  const ApproachPosition p = approach_position(north_runway(), a, feet(100.0));
  const double c = std::cos(3.0 * kDeg), s = std::sin(3.0 * kDeg);
  const double ant_up = 18.0 * s + 3.6 * c, ant_along = 18.0 * c - 3.6 * s;
  const double antenna_height = 30.48 + ant_up;
  EXPECT_NEAR(p.antenna_height_m, antenna_height, 1e-12);
  const double wheels = 304.8 - antenna_height / std::tan(3.0 * kDeg) - ant_along;
  EXPECT_NEAR(p.wheels_along_m, wheels, 1e-9);
  EXPECT_NEAR(p.eye_along_m, wheels + 16.5 * c - 4.9 * s, 1e-9);
  EXPECT_NEAR(p.eye_height_m, 30.48 + 16.5 * s + 4.9 * c, 1e-12);
  EXPECT_NEAR(p.cutoff_depression_deg, 17.0, 1e-12);
  EXPECT_NEAR(p.near_ahead_m, p.eye_height_m / std::tan(17.0 * kDeg), 1e-9);
}

// The acceptance's hand calculation: in a homogeneous fog the far end lies where the slant
// range from the eye is the RVR, √(RVR² − h²) ahead — by night (Allard sets the RVR) and by day
// (Koschmieder does), at 1000 and 1200 ft.
TEST(Approach, HomogeneousFarEndIsTheRvrAlongTheSlant) {
  Scene scene = default_scene();
  const IcaoThreshold icao;
  const AircraftGeometry a;
  for (const double rvr_ft : {1000.0, 1200.0}) {
    for (const double background : {1e-3, 1000.0}) {
      ConditionInputs in;
      in.rvr = feet(rvr_ft);
      in.background = CandelaPerM2(background);
      const Conditions c = resolve_conditions(scene, icao, in);
      const ApproachPosition p = approach_position(scene.runway_ends[0], a, feet(100.0));
      const VisualGroundSegment v = visual_ground_segment(p, c);
      const double rvr = rvr_ft * 0.3048, h = p.eye_height_m;
      EXPECT_NEAR(v.far_ahead_m, std::sqrt(rvr * rvr - h * h), 1e-6)
          << rvr_ft << " ft, B " << background;
      EXPECT_NEAR(v.far_slant_m, rvr, 1e-6);
      EXPECT_EQ(v.far_law, c.extinction.governing);
      EXPECT_NEAR(v.near_ahead_m, h / std::tan(17.5 * kDeg), 1e-9);
      EXPECT_NEAR(v.far_along_m - v.near_along_m, v.length_m(), 1e-9);
    }
  }
}

// Above a shallow layer the far end moves out past the homogeneous one; a deep layer (its top
// far above the eye) is the homogeneous fog again.
TEST(Approach, AShallowLayerLengthensTheSegment) {
  Scene scene = default_scene();
  const IcaoThreshold icao;
  ConditionInputs in;
  in.rvr = feet(1200.0);
  const Conditions homogeneous = resolve_conditions(scene, icao, in);
  FogProfile shape;
  shape.top = Metres(15.0);
  shape.transition_m = Metres(5.0);
  shape.air_sigma = extinction_from_mor(Metres(10000.0));
  in.fog = shape;
  const Conditions shallow = resolve_conditions(scene, icao, in);
  shape.top = Metres(500.0);
  in.fog = shape;
  const Conditions deep = resolve_conditions(scene, icao, in);
  const ApproachPosition p =
      approach_position(scene.runway_ends[0], AircraftGeometry{}, feet(100.0));
  const double base = visual_ground_segment(p, homogeneous).far_ahead_m;
  EXPECT_GT(visual_ground_segment(p, shallow).far_ahead_m, 1.2 * base);
  EXPECT_NEAR(visual_ground_segment(p, deep).far_ahead_m, base, 1e-6);
}

TEST(Approach, AircraftFileRoundTripsAndRefusesBadOnes) {
  AircraftGeometry a;
  a.name = "test \"type\"";
  a.eye = {15.25, 5.125};
  a.glide_slope_antenna = {17.0, -0.5};
  a.approach_pitch_deg = 1.75;
  a.cutoff_deg = 17.5;
  const std::string text = aircraft_toml(a);
  const AircraftGeometry b = parse_aircraft(text, "a.toml");
  EXPECT_EQ(b.name, a.name);
  EXPECT_EQ(b.eye.forward_m, a.eye.forward_m);
  EXPECT_EQ(b.eye.up_m, a.eye.up_m);
  EXPECT_EQ(b.glide_slope_antenna.up_m, a.glide_slope_antenna.up_m);
  EXPECT_EQ(b.approach_pitch_deg, a.approach_pitch_deg);
  EXPECT_EQ(b.cutoff_deg, a.cutoff_deg);
  EXPECT_EQ(aircraft_toml(b), text);
  const auto refused = [](const std::string& t, const std::string& fragment) {
    try {
      (void)parse_aircraft(t, "bad.toml");
      ADD_FAILURE() << "accepted:\n" << t;
    } catch (const AircraftError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  const std::string head = "format = \"caligo.aircraft\"\nversion = 1\n";
  refused("format = \"caligo.scene\"\nversion = 1\n", "bad.toml:1: key 'format'");
  refused(head, "lacks its [eye] table");
  refused(head + "[eye]\nforward_m = 16\nup_m = 5\n[glide_slope_antenna]\nforward_m = 18\n",
          "bad.toml:6: glide_slope_antenna lacks key 'up_m'");
  refused(head + "[eye]\nforward_m = 16\nup_m = 5\nheight = 3\n",
          "bad.toml:6: key 'height' is not");
  refused(head +
              "[eye]\nforward_m = 16\nup_m = 5\n[glide_slope_antenna]\nforward_m = 18\nup_m = "
              "3\n[cockpit]\ncutoff_deg = 90\n",
          "cut-off angle must lie in 0..60");
  refused(head +
              "[eye]\nforward_m = 16\nup_m = 5\n[glide_slope_antenna]\nforward_m = 18\nup_m = "
              "3\n[approach]\npitch_deg = 45\n[cockpit]\ncutoff_deg = 20\n",
          "bad.toml:10: key 'pitch_deg' must lie in -20..20");
}

TEST(Approach, RefusesGeometryWithoutASegment) {
  AircraftGeometry a;
  a.cutoff_deg = 2.0;  // below the 2.5° pitch: the line over the nose points up
  EXPECT_THROW((void)approach_position(north_runway(), a, feet(100.0)), std::invalid_argument);
  EXPECT_THROW((void)approach_position(north_runway(), AircraftGeometry{}, Metres(0.0)),
               std::invalid_argument);
  EXPECT_THROW((void)approach_position(north_runway(), AircraftGeometry{}, feet(100.0), 20.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace caligo
