// The IG session's mapping from CIGI state to the frame (docs/cigi.md), packet by packet.
#include "caligo/host/image_generator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "caligo/core/time.hpp"

namespace caligo::host {
namespace {
namespace cigi = protocol::cigi;

cigi::DecodedMessage message(std::vector<cigi::Packet> packets,
                             cigi::IgMode mode = cigi::IgMode::operate) {
  cigi::IgControl ig;
  ig.ig_mode = mode;
  ig.host_frame = 7;
  cigi::DecodedMessage m;
  m.packets.push_back(ig);
  for (auto& p : packets) m.packets.push_back(p);
  return m;
}

cigi::AtmosphereControl visibility(float m) {
  cigi::AtmosphereControl a;
  a.visibility_m = m;
  return a;
}

cigi::WeatherControl ground_fog(float visibility_m, float base_m, float thickness_m) {
  cigi::WeatherControl w;
  w.layer_id = 0;
  w.weather_enable = true;
  w.visibility_m = visibility_m;
  w.base_elevation_m = base_m;
  w.thickness_m = thickness_m;
  return w;
}

class IgSessionTest : public ::testing::Test {
 protected:
  Scene scene = default_scene();
  IcaoThreshold icao;
};

TEST_F(IgSessionTest, TheGlobalVisibilityIsTheRvrByDefault) {
  IgSession s(scene, icao, ConditionInputs{});
  s.apply(message({visibility(550.0f)}));
  EXPECT_EQ(s.host_frame(), 7U);
  EXPECT_TRUE(s.operating());
  EXPECT_DOUBLE_EQ(s.conditions().rvr.value(), 550.0);
  // And the frame renders the atmosphere the inverse instrument gives for it.
  const ExtinctionSetting want = extinction_for_rvr(Metres(550.0), s.conditions().background,
                                                    s.conditions().instrument_intensity, icao);
  EXPECT_DOUBLE_EQ(s.conditions().extinction.sigma.value(), want.sigma.value());
}

TEST_F(IgSessionTest, AsMorTheVisibilityIsTheKoschmiederRange) {
  IgSessionOptions o;
  o.visibility_is = VisibilityMeaning::mor;
  IgSession s(scene, icao, ConditionInputs{}, o);
  s.apply(message({visibility(300.0f)}));
  EXPECT_NEAR(s.conditions().extinction.sigma.value(), -std::log(0.05) / 300.0, 1e-12);
  EXPECT_GT(s.conditions().rvr.value(), 300.0);  // at night the lights reach further
}

TEST_F(IgSessionTest, AGroundFogLayerOverTheRunwaySetsTheVisibility) {
  IgSession s(scene, icao, ConditionInputs{});
  // The default airport is at 430 m: a layer from 400 to 460 m holds the runway.
  s.apply(message({visibility(5000.0f), ground_fog(250.0f, 400.0f, 60.0f)}));
  EXPECT_DOUBLE_EQ(s.conditions().rvr.value(), 250.0);
  // A layer above the runway leaves the global visibility.
  s.apply(message({ground_fog(250.0f, 500.0f, 60.0f)}));
  EXPECT_DOUBLE_EQ(s.conditions().rvr.value(), 5000.0);
  // Switched off: the global again.
  cigi::WeatherControl off = ground_fog(250.0f, 400.0f, 60.0f);
  off.weather_enable = false;
  s.apply(message({ground_fog(250.0f, 400.0f, 60.0f)}));
  EXPECT_DOUBLE_EQ(s.conditions().rvr.value(), 250.0);
  s.apply(message({off}));
  EXPECT_DOUBLE_EQ(s.conditions().rvr.value(), 5000.0);
  // Cloud layers are not the ground fog.
  cigi::WeatherControl cloud = ground_fog(100.0f, 400.0f, 60.0f);
  cloud.layer_id = 1;
  s.apply(message({cloud}));
  EXPECT_DOUBLE_EQ(s.conditions().rvr.value(), 5000.0);
  EXPECT_GE(s.ignored(), 1U);
}

TEST_F(IgSessionTest, ComponentsSetLightStepsPerCircuitAndTheCalligraphicPath) {
  IgSession s(scene, icao, ConditionInputs{});
  cigi::ShortComponentControl all;
  all.component_class = kSystemComponentClass;
  all.component_id = kLightStepComponent;
  all.instance_id = kAllCircuits;
  all.component_state = 3;
  cigi::ComponentControl approach;
  approach.component_class = kSystemComponentClass;
  approach.component_id = kLightStepComponent;
  approach.instance_id = 1;  // the default scene's "approach" circuit
  approach.component_state = 5;
  s.apply(message({all, approach}));
  EXPECT_EQ(scene.step_groups.at(1), "approach");
  EXPECT_EQ(s.conditions().light_steps.all, 3);
  EXPECT_EQ(s.conditions().light_steps.of(1), 5);
  EXPECT_EQ(s.conditions().light_steps.of(0), 3);
  // The instrument reads the edge circuit (0) at step 3: a quarter of... the table's 5 %.
  const Candela rating = scene.definitions[*scene.runway_ends[0].edge_definition].intensity;
  EXPECT_DOUBLE_EQ(s.conditions().instrument_intensity.value(), 0.05 * rating.value());
  // A step out of range and a circuit the scene does not have: said, not applied.
  approach.component_state = 9;
  cigi::ComponentControl nowhere = approach;
  nowhere.component_state = 2;
  nowhere.instance_id = 40;
  s.apply(message({approach, nowhere}));
  EXPECT_EQ(s.conditions().light_steps.of(1), 5);
  const auto said = s.take_messages();
  ASSERT_EQ(said.size(), 2U);
  EXPECT_NE(said[0].find("light step 9"), std::string::npos);
  EXPECT_NE(said[1].find("circuit 40"), std::string::npos);
  // The calligraphic switch.
  cigi::ShortComponentControl beam;
  beam.component_class = kSystemComponentClass;
  beam.component_id = kCalligraphicComponent;
  beam.component_state = 0;
  EXPECT_TRUE(s.calligraphic());
  s.apply(message({beam}));
  EXPECT_FALSE(s.calligraphic());
  // Another class is not ours.
  cigi::ShortComponentControl other = all;
  other.component_class = 0;
  other.component_state = 1;
  s.apply(message({other}));
  EXPECT_EQ(s.conditions().light_steps.all, 3);
}

TEST_F(IgSessionTest, TheCelestialSphereDateAndHourSetTheSky) {
  IgSession s(scene, icao, ConditionInputs{});
  cigi::CelestialSphereControl c;
  c.date_mmddyyyy = 12132026;
  c.hour = 22;
  c.minute = 5;
  s.apply(message({c}));
  ASSERT_TRUE(s.inputs().time.has_value());
  EXPECT_EQ(*s.inputs().time, parse_iso8601("2026-12-13T22:05Z"));
  ASSERT_TRUE(s.conditions().sky.has_value());
  // A date that is none: said and ignored.
  c.date_mmddyyyy = 13402026;
  s.apply(message({c}));
  EXPECT_EQ(*s.inputs().time, parse_iso8601("2026-12-13T22:05Z"));
  EXPECT_EQ(s.take_messages().size(), 1U);
}

TEST_F(IgSessionTest, TheEyeIsTheOwnshipWithItsViewOffset) {
  IgSession s(scene, icao, ConditionInputs{});
  EXPECT_FALSE(s.ready());
  cigi::EntityControl e;
  e.entity_id = 0;
  e.lat_deg = scene.origin.latitude_deg;
  e.lon_deg = scene.origin.longitude_deg;
  e.alt_m = scene.origin.elevation.value() + 50.0;
  e.yaw_deg = 280.0f;
  cigi::ViewControl v;
  v.entity_id = 0;
  v.z_enable = true;
  v.z_m = -1.5f;  // 1.5 m above the entity's reference point (z down)
  v.x_m = 99.0f;  // not enabled: not applied
  s.apply(message({e, v}));
  EXPECT_TRUE(s.ready());
  const EyePoint eye = s.eye();
  EXPECT_NEAR(eye.east_m, 0.0, 1e-6);
  EXPECT_NEAR(eye.up_m, 51.5, 1e-6);
  EXPECT_NEAR(eye.heading_deg, 280.0, 1e-9);
  // Another entity is not the ownship; a position off the Earth is refused.
  cigi::EntityControl other = e;
  other.entity_id = 3;
  other.alt_m = 9000.0;
  cigi::EntityControl wild = e;
  wild.lat_deg = std::nan("");
  s.apply(message({other, wild}));
  EXPECT_NEAR(s.eye().up_m, 51.5, 1e-6);
  EXPECT_EQ(s.take_messages().size(), 1U);
}

TEST_F(IgSessionTest, RatesMoveTheOwshipOnFromItsLastPosition) {
  IgSession s(scene, icao, ConditionInputs{});
  cigi::EntityControl e;
  e.lat_deg = scene.origin.latitude_deg;
  e.lon_deg = scene.origin.longitude_deg;
  e.alt_m = scene.origin.elevation.value() + 100.0;
  e.yaw_deg = 90.0f;  // heading east
  cigi::RateControl world;
  world.x_m_s = 10.0f;  // 10 m/s north whatever the heading
  world.z_m_s = 2.0f;   // sinking 2 m/s
  world.yaw_deg_s = 3.0f;
  s.apply(message({e, world}), 5.0);
  const EyePoint at = s.eye(5.0), later = s.eye(6.0);
  EXPECT_NEAR(at.north_m, 0.0, 1e-6);
  EXPECT_NEAR(later.north_m - at.north_m, 10.0, 1e-3);
  EXPECT_NEAR(later.east_m - at.east_m, 0.0, 1e-3);
  EXPECT_NEAR(later.up_m - at.up_m, -2.0, 1e-3);
  EXPECT_NEAR(later.heading_deg, 93.0, 1e-4);
  EXPECT_NEAR(s.eye().north_m, 0.0, 1e-6);  // no time given: the host's position as sent
  // Local: x along the body, heading east.
  cigi::RateControl local = world;
  local.coordinate_system = true;
  local.z_m_s = 0.0f;
  local.yaw_deg_s = 0.0f;
  s.apply(message({e, local}), 10.0);
  const EyePoint moved = s.eye(12.0);
  EXPECT_NEAR(moved.east_m, 20.0, 1e-3);
  EXPECT_NEAR(moved.north_m, 0.0, 1e-3);
  // New rates without a new position run on from where the old ones took the ownship.
  cigi::RateControl north = world;
  north.z_m_s = 0.0f;
  north.yaw_deg_s = 0.0f;
  s.apply(message({north}), 12.0);
  const EyePoint turned = s.eye(13.0);
  EXPECT_NEAR(turned.east_m, 20.0, 1e-3);
  EXPECT_NEAR(turned.north_m, 10.0, 1e-3);
  // Another entity's rates and an articulated part's are not the ownship's.
  cigi::RateControl other = world;
  other.entity_id = 4;
  cigi::RateControl part = world;
  part.apply_to_articulated_part = true;
  const std::uint64_t ignored = s.ignored();
  s.apply(message({other, part}), 12.0);
  EXPECT_EQ(s.ignored(), ignored + 2);
}

// A host flying north at 70 m/s, one frame every 50 ms, each with its timestamp (10 µs units,
// from `first_10us`, wrapping at 2^32), the ownship's Entity Control and its Rate Control; the
// frame k reaching the IG at host time plus `delay_s(k)`. The IG draws at 60 Hz on its own clock
// and reads each frame that has come before it draws. Returns each drawn frame's IG time and
// the eye's north.
struct Drawn {
  double t_s, north_m;
};
// One host frame of that flight: the ownship `north_m` north of the scene's origin, 100 m up,
// flying north at 70 m/s, stamped `stamp_10us`.
cigi::DecodedMessage flying_north(const geodesy::SceneFrame& frame, double north_m,
                                  std::uint32_t stamp_10us) {
  const geodesy::GeodeticPoint p = frame.to_geodetic(0.0, north_m, 100.0);
  cigi::EntityControl e;
  e.lat_deg = p.lat_deg, e.lon_deg = p.lon_deg, e.alt_m = p.height_m;
  cigi::RateControl r;
  r.x_m_s = 70.0f;
  cigi::DecodedMessage m = message({e, r});
  auto& ig = std::get<cigi::IgControl>(m.packets.front());
  ig.timestamp_valid = true;
  ig.timestamp_10us = stamp_10us;
  return m;
}
template <class Delay>
std::vector<Drawn> fly_north(const Scene& scene, const ThresholdModel& threshold,
                             std::uint32_t first_10us, Delay delay_s, double seconds = 4.0) {
  constexpr double kSpeed = 70.0, kPeriod = 0.05;
  IgSession s(scene, threshold, ConditionInputs{});
  const geodesy::SceneFrame frame(scene.origin);
  std::vector<Drawn> out;
  long long k = 0;
  const auto arrival = [&](long long j) { return static_cast<double>(j) * kPeriod + delay_s(j); };
  for (int j = 0; j < static_cast<int>(seconds * 60.0); ++j) {
    const double now = static_cast<double>(j) / 60.0;
    while (arrival(k) <= now) {
      const double t = static_cast<double>(k) * kPeriod;
      s.apply(flying_north(frame, kSpeed * t, first_10us + static_cast<std::uint32_t>(k * 5000)),
              arrival(k));
      ++k;
    }
    if (s.ready()) out.push_back({now, s.eye(now).north_m});
  }
  return out;
}

TEST_F(IgSessionTest, HostTimestampsCarryTheEyeOnThroughLateDatagrams) {
  // 2 ms on the network, every seventh frame 30 ms more and every fifth 8 ms more: read against
  // the arrival, the late frame's rates overshoot and its position pulls the eye back ~2 m.
  const auto jitter = [](long long k) {
    return 0.002 + (k % 7 == 3 ? 0.030 : 0.0) + (k % 5 == 1 ? 0.008 : 0.0);
  };
  // Timestamps from just before the counter wraps (at 2^32 x 10 µs, 11.9 hours), on frame 10,
  // a late one (read as a restarted clock, it would set the offset to its 32 ms).
  const auto drawn = fly_north(scene, icao, 0u - 10u * 5000u, jitter);
  ASSERT_GT(drawn.size(), 200u);
  double worst = 0.0;
  for (std::size_t i = 0; i < drawn.size(); ++i) {
    // Where the host had the ownship 2 ms (the least delay) before the IG's time.
    worst = std::max(worst, std::fabs(drawn[i].north_m - 70.0 * (drawn[i].t_s - 0.002)));
    if (i > 0) {
      ASSERT_GE(drawn[i].north_m, drawn[i - 1].north_m) << "at " << drawn[i].t_s << " s";
    }
  }
  // The offset leaks 1 ms a second between frames read at the least delay, at most 150 ms apart
  // (frames 9 and 12): 70 m/s x 150 ms x 1e-3 = 10.5 mm.
  EXPECT_LT(worst, 0.0105) << "m from the host's track";
}

TEST_F(IgSessionTest, TheHostClockIsFollowedWhenItDriftsOrRestarts) {
  // A host clock 100 ppm slower than the IG's: the delay grows 0.1 ms a second, 10 ms in 100 s;
  // the offset follows it (a plain least delay would leave the eye 0.7 m ahead by then).
  const auto drift = [](long long k) { return 0.002 + 1e-4 * static_cast<double>(k) * 0.05; };
  const auto drawn = fly_north(scene, icao, 0, drift, 100.0);
  const Drawn& last = drawn.back();
  const double host_t = (last.t_s - 0.002) / (1.0 + 1e-4);
  EXPECT_NEAR(last.north_m, 70.0 * host_t, 0.02);

  // The host restarts with its timestamps from zero, 20 s into the session: the IG reads its
  // clock afresh instead of taking every frame as 20 s old.
  IgSession s(scene, icao, ConditionInputs{});
  const geodesy::SceneFrame frame(scene.origin);
  const auto send = [&](double host_s, double arrival_s, double north_m) {
    s.apply(flying_north(frame, north_m, static_cast<std::uint32_t>(std::llround(host_s * 1e5))),
            arrival_s);
  };
  send(18.0, 18.002, 0.0);
  // A frame 2 s late (the host stalled, or the network): older than the IG's reading of the
  // host clock, moved on to it, not taken for a new clock (the offset leaked 2 ms meanwhile).
  send(18.05, 20.002, 3.5);
  EXPECT_NEAR(s.eye(20.002).north_m, 70.0 * (2.0 - 1e-3 * 2.0), 1e-6);
  send(20.0, 20.002, 140.0);
  send(0.0, 20.052, 0.0);  // restarted
  EXPECT_NEAR(s.eye(20.062).north_m, 0.7, 1e-3);
  // And a host that stops sending timestamps: the arrival times from then on (the 50 ms before
  // it with the offset's leak, 70 m/s x 50 ms x 1e-3 = 3.5 mm short).
  cigi::RateControl r;
  r.x_m_s = 70.0f;
  cigi::DecodedMessage plain = message({r});
  s.apply(plain, 20.102);
  EXPECT_NEAR(s.eye(20.102).north_m, 70.0 * 0.05 - 0.0035, 1e-6);
  EXPECT_NEAR(s.eye(20.112).north_m, 70.0 * 0.06 - 0.0035, 1e-6);
}

TEST_F(IgSessionTest, ResetForgetsTheHostsStateAndStandbyDrawsNothing) {
  ConditionInputs base;
  base.rvr = Metres(1000.0);
  IgSession s(scene, icao, base);
  cigi::EntityControl e;
  e.lat_deg = scene.origin.latitude_deg;
  e.lon_deg = scene.origin.longitude_deg;
  s.apply(message({e, visibility(200.0f)}));
  EXPECT_TRUE(s.ready());
  EXPECT_DOUBLE_EQ(s.conditions().rvr.value(), 200.0);
  s.apply(message({}, cigi::IgMode::reset_standby));
  EXPECT_FALSE(s.operating());
  EXPECT_FALSE(s.ready());
  EXPECT_DOUBLE_EQ(s.conditions().rvr.value(), 1000.0);
}

TEST_F(IgSessionTest, AVisibilityNoAtmosphereGivesKeepsTheConditionsBefore) {
  ConditionInputs base;
  base.instrument.koschmieder_cutoff_enabled = true;  // FAA rule: at night only lights count
  IgSession s(scene, icao, base);
  s.apply(message({visibility(400.0f)}));
  EXPECT_DOUBLE_EQ(s.conditions().rvr.value(), 400.0);
  // 500 km by night with the cut-off: even in clear air the edge lights fall below threshold
  // first (sqrt(I / E_t) is about 100 km).
  s.apply(message({visibility(500000.0f)}));
  EXPECT_DOUBLE_EQ(s.conditions().rvr.value(), 400.0);
  EXPECT_EQ(s.take_messages().size(), 1U);
}

}  // namespace
}  // namespace caligo::host
