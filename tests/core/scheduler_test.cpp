#include "caligo/core/scheduler.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "caligo/core/conditions.hpp"

namespace caligo {
namespace {

// Beam-frame components of the direction from a light to the eye, built independently of the
// scheduler: forward along the axis (azimuth, elevation setting), right horizontal, up = r × f.
double beam_fraction(const LightDefinition& d, double axis_azimuth_deg, double vx, double vy,
                     double vz) {
  const double az = axis_azimuth_deg * kDeg, el = d.beam.elevation_setting_deg * kDeg;
  const double f[3] = {std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el)};
  const double r[3] = {std::cos(az), -std::sin(az), 0.0};
  const double u[3] = {r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2],
                       r[0] * f[1] - r[1] * f[0]};
  return d.beam.fraction(vx * f[0] + vy * f[1] + vz * f[2], vx * r[0] + vy * r[1] + vz * r[2],
                         vx * u[0] + vy * u[1] + vz * u[2]);
}

// The range beyond which no light of a row of `kind` (lights facing the approach to end 0) is
// visible, found along the row continuously: every 0.1 m from the eye to the row's last light a
// virtual light of the row's definition is evaluated in double precision.
double continuous_crossing(const Scene& s, LightKind kind, const FrameConditions& f,
                           const Channel& channel) {
  const RunwayEnd& e = s.runway_ends[0];
  const double h = e.heading_deg * kDeg;
  const double toward_approach = std::fmod(e.heading_deg + 180.0, 360.0);
  struct Row {
    double y, z, last_x, axis;
    std::map<double, std::uint32_t> definition_by_x;
  };
  std::map<long, Row> rows;
  for (const LightPoint& p : s.lights) {
    if (p.kind != kind) continue;
    if (std::fabs(std::remainder(p.axis_azimuth_deg - toward_approach, 360.0)) > 10) continue;
    const double de = p.east_m - e.threshold_east_m, dn = p.north_m - e.threshold_north_m;
    const double x = de * std::sin(h) + dn * std::cos(h);
    const double y = -de * std::cos(h) + dn * std::sin(h);
    Row& row = rows[std::lround(y * 100)];
    row.y = y, row.z = p.up_m, row.axis = p.axis_azimuth_deg;
    row.last_x = std::max(row.last_x, x);
    row.definition_by_x[x] = p.definition;
  }
  const ViewBasis view = channel_basis(f.eye, channel);
  double crossing = 0.0;
  for (const auto& [key, row] : rows) {
    for (double x = row.last_x; x > 0.0; x -= 0.1) {
      const double east = e.threshold_east_m + x * std::sin(h) - row.y * std::cos(h);
      const double north = e.threshold_north_m + x * std::cos(h) + row.y * std::sin(h);
      if (!project(view, channel, f.eye, east, north, row.z).inside) continue;
      auto it = row.definition_by_x.lower_bound(x);
      if (it == row.definition_by_x.end()) --it;
      const LightDefinition& d = s.definitions[it->second];
      const double vx = f.eye.east_m - east, vy = f.eye.north_m - north, vz = f.eye.up_m - row.z;
      const double range = std::sqrt(vx * vx + vy * vy + vz * vz);
      const double i = intensity_at_step(d.intensity, f.light_steps.of(d.step_group)).value() *
                       beam_fraction(d, row.axis, vx, vy, vz);
      const double e_lx = i * std::exp(-f.sigma.value() * range) / (range * range);
      if (e_lx >= f.threshold.value()) {
        crossing = std::max(crossing, range);
        break;  // the farthest point of this row that reaches threshold
      }
    }
  }
  return crossing;
}

struct Case {
  double rvr_ft;
  double background_cd_m2;
};

class OnTheRunway : public ::testing::TestWithParam<Case> {};

// Acceptance: on the runway at the aiming point, for RVR 150-2400 ft by day and by night, the
// farthest visible light of each kind lies within one light spacing of the range at which that
// kind's intensity meets threshold; for the instrument's lights (the edge lights) that range is the
// RVR itself wherever Allard's law governs.
TEST_P(OnTheRunway, FarthestVisibleLightMeetsThresholdRange) {
  const Scene scene = default_scene();
  const IcaoThreshold icao;
  ConditionInputs in;
  in.rvr = feet(GetParam().rvr_ft);
  in.background = CandelaPerM2(GetParam().background_cd_m2);
  const Conditions c = resolve_conditions(scene, icao, in);
  // A 180° view (three 60° channels): at CAT IIIb the edge lights at the RVR are 31° off the
  // line of sight, outside a single forward channel.
  const std::vector<Channel> channels = side_by_side_channels(3);
  const FrameConditions f = c.frame(eye_on_approach(scene.runway_ends[0], Metres(0.0)));
  const LightpointScheduler scheduler(scene, channels);
  const FrameSchedule frame = scheduler.schedule(f);

  const std::pair<LightKind, double> kinds[] = {
      {LightKind::edge, 60.0}, {LightKind::centreline, 15.0}, {LightKind::tdz, 30.0}};
  for (const auto& [kind, spacing] : kinds) {
    double crossing = 0.0;
    for (const Channel& ch : channels) {
      crossing = std::max(crossing, continuous_crossing(scene, kind, f, ch));
    }
    const double farthest = frame.farthest_visible_m[static_cast<int>(kind)];
    EXPECT_LE(farthest, crossing + 0.5) << to_string(kind);
    EXPECT_GE(farthest, crossing - spacing) << to_string(kind);
    if (kind == LightKind::edge && c.extinction.governing == GoverningLaw::allard) {
      EXPECT_NEAR(crossing, in.rvr.value(), 0.5) << "edge lights meet threshold at the RVR";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(RvrDayNight, OnTheRunway,
                         ::testing::Values(Case{150, 1e-3}, Case{700, 1e-3}, Case{1200, 1e-3},
                                           Case{1800, 1e-3}, Case{2400, 1e-3}, Case{150, 1e4},
                                           Case{700, 1e4}, Case{1200, 1e4}, Case{1800, 1e4},
                                           Case{2400, 1e4}));

FrameConditions night_frame(const Scene& scene, double rvr_ft, Metres eye_distance) {
  const IcaoThreshold icao;
  ConditionInputs in;
  in.rvr = feet(rvr_ft);
  const Conditions c = resolve_conditions(scene, icao, in);
  return c.frame(eye_on_approach(scene.runway_ends[0], eye_distance));
}

TEST(Scheduler, KernelAgreesWithTheScalarBeamAndAllard) {
  const Scene scene = default_scene();
  const FrameConditions f = night_frame(scene, 2400, Metres(500.0));
  const LightpointScheduler scheduler(scene, side_by_side_channels(1));
  const FrameSchedule frame = scheduler.schedule(f);
  int checked = 0;
  for (const ChannelLights& c : frame.channels) {
    for (const auto* list : {&c.raster, &c.calligraphic}) {
      for (const ScheduledLight& l : *list) {
        const LightPoint& p = scene.lights[l.id];
        const LightDefinition& d = scene.definitions[p.definition];
        const double vx = f.eye.east_m - p.east_m, vy = f.eye.north_m - p.north_m,
                     vz = f.eye.up_m - p.up_m;
        const double range = std::sqrt(vx * vx + vy * vy + vz * vz);
        const double shines =
            !d.sector || d.sector->shines_toward(std::hypot(vx, vy), vz) ? 1.0 : 0.0;
        const double i = intensity_at_step(d.intensity, f.light_steps.of(d.step_group)).value() *
                         beam_fraction(d, p.axis_azimuth_deg, vx, vy, vz) * shines;
        EXPECT_NEAR(l.range_m / range, 1.0, 1e-6);
        EXPECT_NEAR(l.intensity_cd, i, 1e-4 * i + 1e-3);
        const double e = allard_illuminance(Candela(i), f.sigma, Metres(range)).value();
        EXPECT_NEAR(l.illuminance_lx / e, 1.0, 2e-5);
        EXPECT_NEAR(l.visibility_ratio / (e / f.threshold.value()), 1.0, 2e-5);
        EXPECT_NEAR(l.angular_size_arcmin, to_arc_minutes(Radians(d.lens_diameter.value() / range)),
                    1e-4);
        // Where the light lands: the double-precision projection, to a hundredth of a pixel.
        const Channel& ch = scheduler.channels()[l.channel];
        const ScreenPoint sp =
            project(channel_basis(f.eye, ch), ch, f.eye, p.east_m, p.north_m, p.up_m);
        EXPECT_TRUE(sp.inside);
        EXPECT_NEAR(l.screen_x_px, sp.x_px, 0.01);
        EXPECT_NEAR(l.screen_y_px, sp.y_px, 0.01);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 100);
}

// Fog with height: each light's illuminance against Allard's law with the optical depth of its
// line of sight from the profile's closed form in double (FogProfile::optical_depth, itself held
// to numerical integration in fog_profile_test), for eyes in the layer, in its transition and
// above it, both transitions.
TEST(Scheduler, InLayeredFogEachLightSeesItsLineOfSightsOpticalDepth) {
  const Scene scene = default_scene();
  const RunwayEnd& end = scene.runway_ends[0];
  const IcaoThreshold icao;
  for (const FogTransition transition : {FogTransition::exponential, FogTransition::linear}) {
    ConditionInputs in;
    in.rvr = feet(1200.0);
    FogProfile shape;
    shape.top = Metres(30.0);
    shape.transition = transition;
    shape.transition_m = Metres(12.0);
    shape.air_sigma = extinction_from_mor(Metres(10000.0));
    in.fog = shape;
    const Conditions c = resolve_conditions(scene, icao, in);
    ASSERT_TRUE(c.fog.has_value());
    for (const double eye_height : {5.0, 36.0, 60.0, 150.0}) {
      // On the approach, 3 degrees above the threshold, looking down the glide path.
      const double before = (eye_height - 5.0) / std::tan(3.0 * kDeg) + 100.0;
      const double h = end.heading_deg * kDeg;
      EyePoint eye{end.threshold_east_m - before * std::sin(h),
                   end.threshold_north_m - before * std::cos(h), eye_height, end.heading_deg, -3.0};
      const FrameConditions f = c.frame(eye);
      SchedulerOptions options;
      options.cull_visibility_ratio = 1e-12;  // every light in view, however faint
      const LightpointScheduler scheduler(scene, side_by_side_channels(1, 90.0), options);
      const FrameSchedule frame = scheduler.schedule(f);
      int checked = 0;
      for (const ChannelLights& ch : frame.channels) {
        for (const auto* list : {&ch.raster, &ch.calligraphic}) {
          for (const ScheduledLight& l : *list) {
            const LightPoint& p = scene.lights[l.id];
            const double vx = eye.east_m - p.east_m, vy = eye.north_m - p.north_m,
                         vz = eye.up_m - p.up_m;
            const double range = std::sqrt(vx * vx + vy * vy + vz * vz);
            const double tau = c.fog->optical_depth(
                Metres(p.up_m - c.ground_up_m), Metres(eye.up_m - c.ground_up_m), Metres(range));
            if (tau > 80.0) continue;  // below float's smallest normal illuminance
            const double e = l.intensity_cd * std::exp(-tau) / (range * range);
            EXPECT_NEAR(l.illuminance_lx / e, 1.0, 1e-4)
                << to_string(transition) << " eye " << eye_height << " m, light " << l.id << " at "
                << range << " m, tau " << tau;
            ++checked;
          }
        }
      }
      EXPECT_GT(checked, 50) << "eye " << eye_height << " m";
    }
  }
}

// A profile that is one sigma everywhere is the homogeneous atmosphere: the same lights, the
// same illuminances within float's precision.
TEST(Scheduler, AHomogeneousProfileIsTheHomogeneousAtmosphere) {
  const Scene scene = default_scene();
  FrameConditions plain = night_frame(scene, 1200, Metres(300.0));
  FrameConditions layered = plain;
  layered.fog = FogProfile::homogeneous(plain.sigma);
  const LightpointScheduler scheduler(scene, side_by_side_channels(3));
  const FrameSchedule a = scheduler.schedule(plain), b = scheduler.schedule(layered);
  ASSERT_EQ(a.counts.visible, b.counts.visible);
  ASSERT_GT(a.counts.visible, 50);
  for (std::size_t c = 0; c < a.channels.size(); ++c) {
    ASSERT_EQ(a.channels[c].calligraphic.size(), b.channels[c].calligraphic.size());
    for (std::size_t k = 0; k < a.channels[c].calligraphic.size(); ++k) {
      const ScheduledLight &x = a.channels[c].calligraphic[k], &y = b.channels[c].calligraphic[k];
      EXPECT_EQ(x.id, y.id);
      EXPECT_NEAR(y.illuminance_lx / x.illuminance_lx, 1.0, 1e-5);
    }
  }
  EXPECT_DOUBLE_EQ(a.cull_radius_m, b.cull_radius_m);
}

// Above the layer the lights reach farther: the cull radius follows the clearest air any line
// of sight can cross, so no light that could be seen is cut.
TEST(Scheduler, AboveTheLayerTheCullRadiusFollowsTheClearAir) {
  const Scene scene = default_scene();
  FrameConditions f = night_frame(scene, 600, Metres(1500.0));
  const LightpointScheduler scheduler(scene, side_by_side_channels(3));
  const double homogeneous = scheduler.schedule(f).cull_radius_m;
  FogProfile shape;
  shape.air_sigma = extinction_from_mor(Metres(10000.0));
  f.fog = fog_for_instrument(shape, f.sigma);
  const double layered = scheduler.schedule(f).cull_radius_m;
  EXPECT_GT(layered, 5.0 * homogeneous);
}

// Flight visibility: rows of five lights 1 m apart across the line of sight at 0.5 to 8 km, in
// clear air with E_t = 1e-4 lx and 1000 cd lights, so that a light alone has V = 1e7 / D² (40 at
// 500 m, 0.625 at 4 km, 0.156 at 8 km). Within 2 arcmin (the rows beyond 1.72 km) the five are one
// point source of 5 V: the row at 4 km (3.1) is seen, the one at 8 km (0.78) is not; nearer rows
// are judged light by light. Each light keeps its own illuminance.
TEST(Scheduler, LightsWithinOneResolutionElementAreOnePointSource) {
  Scene s;
  LightDefinition d;
  d.name = "row";
  d.intensity = Candela(1000.0);
  d.beam.omnidirectional = true;
  s.definitions.push_back(d);
  const double distances[] = {500.0, 1000.0, 2000.0, 4000.0, 8000.0};
  for (int r = 0; r < 5; ++r) {
    const double bearing = (r - 2) * 6.0 * kDeg;  // each row at its own bearing
    for (int k = 0; k < 5; ++k) {
      LightPoint p;
      const double across = (k - 2) * 1.0;
      p.east_m = distances[r] * std::sin(bearing) + across * std::cos(bearing);
      p.north_m = distances[r] * std::cos(bearing) - across * std::sin(bearing);
      p.id = static_cast<std::uint32_t>(s.lights.size());
      s.lights.push_back(p);
    }
  }
  FrameConditions f;
  f.sigma = PerMetre(0.0);
  f.threshold = Lux(1e-4);
  f.eye = EyePoint{0.0, 0.0, 0.0, 0.0, 0.0};
  const LightpointScheduler scheduler(s, side_by_side_channels(1));
  const auto visible_rows = [&](const FrameSchedule& fs) {
    std::map<int, int> rows;  // row -> lights drawn
    for (const ScheduledLight& l : fs.channels[0].raster) ++rows[static_cast<int>(l.id / 5)];
    for (const ScheduledLight& l : fs.channels[0].calligraphic) ++rows[static_cast<int>(l.id / 5)];
    return rows;
  };
  // Each light alone: the rows at 0.5, 1 and 2 km.
  const FrameSchedule alone = scheduler.schedule(f);
  EXPECT_EQ(visible_rows(alone), (std::map<int, int>{{0, 5}, {1, 5}, {2, 5}}));
  EXPECT_EQ(alone.counts.visible, 15);
  // Coalescing within 2 arcmin: the row at 4 km joins them.
  f.coalesce_rad = 2.0 / 60.0 * kDeg;
  const FrameSchedule joined = scheduler.schedule(f);
  EXPECT_EQ(visible_rows(joined), (std::map<int, int>{{0, 5}, {1, 5}, {2, 5}, {3, 5}}));
  EXPECT_EQ(joined.counts.visible, 20);
  EXPECT_NEAR(joined.farthest_visible_m[static_cast<int>(LightKind::other)], 4000.0, 1.0);
  for (const auto* list : {&joined.channels[0].raster, &joined.channels[0].calligraphic}) {
    for (const ScheduledLight& l : *list) {
      const LightPoint& p = s.lights[l.id];
      const double range = std::hypot(p.east_m, p.north_m);
      EXPECT_NEAR(l.illuminance_lx / (1000.0 / (range * range)), 1.0, 1e-5);  // its own
    }
  }
  // A wider element (5 arcmin) joins the rows at 1 km too, and the row at 8 km stays below.
  f.coalesce_rad = 5.0 / 60.0 * kDeg;
  EXPECT_EQ(scheduler.schedule(f).counts.visible, 20);
  // Bit-identical whatever the thread count.
  SchedulerOptions four;
  four.threads = 4;
  const LightpointScheduler threaded(s, side_by_side_channels(1), four);
  f.coalesce_rad = 2.0 / 60.0 * kDeg;
  const FrameSchedule t = threaded.schedule(f);
  ASSERT_EQ(t.channels[0].raster.size(), joined.channels[0].raster.size());
  for (std::size_t k = 0; k < t.channels[0].raster.size(); ++k) {
    EXPECT_EQ(std::memcmp(&t.channels[0].raster[k], &joined.channels[0].raster[k],
                          sizeof(ScheduledLight)),
              0);
  }
}

// The setting in flight mode: the instrument's row seen from V on a 3° approach holds
// N = ε V / (tan 3° · 60 m) lights in one point source (at least one), and σ puts N edge lights
// at threshold at V (or Koschmieder's 3/V, whichever is larger): the same as the RVR setting
// within the RVR's range, a thicker atmosphere beyond it.
TEST(Scheduler, FlightVisibilitySetsTheAtmosphereForTheCoalescedRow) {
  const Scene scene = default_scene();
  const IcaoThreshold icao;
  const double eps = 2.0 / 60.0 * kDeg;
  for (const double v : {365.76, 1609.344, 4828.032, 8046.72}) {
    ConditionInputs in;
    in.rvr = Metres(v);
    const Conditions rvr_mode = resolve_conditions(scene, icao, in);
    in.visibility_mode = VisibilityMode::flight;
    const Conditions flight = resolve_conditions(scene, icao, in);
    const double n = std::max(1.0, eps * v / (std::tan(3.0 * kDeg) * 60.0));
    EXPECT_NEAR(flight.coalesced_lights, n, 1e-12);
    const double et = flight.extinction.threshold.value();
    const double sigma = std::max(-std::log(0.05) / v, -std::log(v * v * et / (10000.0 * n)) / v);
    EXPECT_NEAR(flight.extinction.sigma.value() / sigma, 1.0, 1e-9) << v << " m";
    EXPECT_NEAR(flight.coalesce_rad, eps, 1e-15);
    EXPECT_EQ(flight.frame(EyePoint{}).coalesce_rad, flight.coalesce_rad);
    EXPECT_EQ(rvr_mode.frame(EyePoint{}).coalesce_rad, 0.0);
    if (n == 1.0) {
      EXPECT_DOUBLE_EQ(flight.extinction.sigma.value(), rvr_mode.extinction.sigma.value());
    } else {
      EXPECT_GT(flight.extinction.sigma.value(), rvr_mode.extinction.sigma.value());
    }
  }
  ConditionInputs bad;
  bad.visibility_mode = VisibilityMode::flight;
  bad.mor = Metres(1000.0);
  EXPECT_THROW((void)resolve_conditions(scene, icao, bad), std::invalid_argument);
}

Scene one_light(double axis_azimuth_deg) {
  Scene s;
  LightDefinition d;
  d.name = "test";
  d.intensity = Candela(1000.0);
  s.definitions.push_back(d);
  LightPoint p;
  p.east_m = 0.0, p.north_m = 100.0;
  p.axis_azimuth_deg = axis_azimuth_deg;
  s.lights.push_back(p);
  return s;
}

TEST(Scheduler, SeenFromBehindItsBeamALightDeliversNothing) {
  FrameConditions f;
  f.sigma = PerMetre(0.0);
  f.threshold = Lux(1e-9);
  f.eye = EyePoint{};  // at the origin looking north, at the light 100 m away
  const auto drawn = [&](double axis) {
    const LightpointScheduler s(one_light(axis), side_by_side_channels(1));
    return s.schedule(f).counts.raster + s.schedule(f).counts.calligraphic;
  };
  EXPECT_EQ(drawn(180.0), 1);  // shining south, toward the eye
  EXPECT_EQ(drawn(0.0), 0);    // shining north, away from it
  EXPECT_EQ(drawn(90.0), 0);   // sideways: 90° off axis
}

// The PAPI's signal (FAA AC 150/5340-30; ICAO Annex 14 5.3.5): from an eye at an elevation
// angle θ seen from the bar (3° path; transitions 3°30', 3°10', 2°50', 2°30' from the runway
// outward), each unit shows white when θ is at or above its transition, red below — on the path
// two white (outer) and two red (inner), one red more for each step below. Counted from what the
// scheduler draws, at night in clear air 2 km out, each unit its white or its red light, never
// both (the transition is a step).
TEST(Scheduler, ThePapiShowsWhiteAboveEachUnitsAngleAndRedBelow) {
  const Scene scene = default_scene();
  const RunwayEnd& e = scene.runway_ends[0];
  const LightpointScheduler scheduler(scene, side_by_side_channels(1));
  double bar_up = 0.0;
  for (const LightPoint& p : scene.lights) {
    if (p.kind == LightKind::papi) bar_up = p.up_m;
  }
  // θ, then the red units the signal has: nearest the runway first.
  const std::vector<std::pair<double, std::vector<bool>>> cases{{4.0, {false, false, false, false}},
                                                                {3.3, {true, false, false, false}},
                                                                {3.0, {true, true, false, false}},
                                                                {2.7, {true, true, true, false}},
                                                                {2.0, {true, true, true, true}}};
  for (const auto& [theta_deg, red] : cases) {
    FrameConditions f = night_frame(scene, 6000, Metres(500.0));
    f.sigma = PerMetre(1e-5);
    const double d = 2000.0;  // from the bar, along the centreline extended
    const double h = e.heading_deg * kDeg, x = kAimingPointM - d;
    f.eye.east_m = e.threshold_east_m + x * std::sin(h);
    f.eye.north_m = e.threshold_north_m + x * std::cos(h);
    f.eye.up_m = bar_up + d * std::tan(theta_deg * kDeg);
    f.eye.pitch_deg = -theta_deg;
    std::map<double, std::pair<int, int>> by_unit;  // lateral offset → (white, red) drawn
    for (const ChannelLights& c : scheduler.schedule(f).channels) {
      for (const auto* list : {&c.raster, &c.calligraphic}) {
        for (const ScheduledLight& l : *list) {
          const LightPoint& p = scene.lights[l.id];
          if (p.kind != LightKind::papi) continue;
          const double lateral = -(p.east_m - e.threshold_east_m) * std::cos(h) +
                                 (p.north_m - e.threshold_north_m) * std::sin(h);
          auto& [white, reds] = by_unit[std::round(lateral)];
          (scene.definitions[p.definition].signal == SignalColour::red ? reds : white) += 1;
        }
      }
    }
    ASSERT_EQ(by_unit.size(), 4U) << "at " << theta_deg << " deg";
    std::size_t k = 0;  // by_unit is ordered by lateral offset: nearest the runway first
    for (const auto& [lateral, drawn] : by_unit) {
      EXPECT_EQ(drawn, red[k] ? std::make_pair(0, 1) : std::make_pair(1, 0))
          << "at " << theta_deg << " deg, the unit " << lateral << " m left of the centreline";
      ++k;
    }
  }
}

// A tri-colour VASI for a 3° path, seen from 2 km up the approach at each elevation: one colour at
// a time, red below 2.5°, green from 2.5° to 3.5°, amber above (FAA AIM 2-1-2).
TEST(Scheduler, ATriColourVasiShowsRedGreenAndAmberUpThePath) {
  Scene scene = default_scene();
  LightingObject o;
  o.type = LightingObject::Type::tricolour_vasi;
  o.east_m = 3000.0, o.north_m = 3000.0;  // clear of the runway's lights
  o.heading_deg = 90.0;                   // the approach flies east
  add_lighting_object(scene, o);
  const LightpointScheduler scheduler(scene, side_by_side_channels(1));
  const std::vector<std::pair<double, SignalColour>> cases{
      {1.5, SignalColour::red},   {2.45, SignalColour::red},   {2.55, SignalColour::green},
      {3.0, SignalColour::green}, {3.45, SignalColour::green}, {3.55, SignalColour::yellow},
      {5.0, SignalColour::yellow}};
  for (const auto& [theta_deg, colour] : cases) {
    FrameConditions f = night_frame(scene, 6000, Metres(500.0));
    f.sigma = PerMetre(1e-5);
    const double d = 2000.0;  // west of the unit, on its approach
    f.eye.east_m = o.east_m - d;
    f.eye.north_m = o.north_m;
    f.eye.up_m = 0.5 + d * std::tan(theta_deg * kDeg);  // the unit's lamp is 0.5 m up
    f.eye.heading_deg = 90.0;
    f.eye.pitch_deg = -theta_deg;
    std::vector<SignalColour> seen;
    for (const ChannelLights& c : scheduler.schedule(f).channels) {
      for (const auto* list : {&c.raster, &c.calligraphic}) {
        for (const ScheduledLight& l : *list) {
          const LightDefinition& def = scene.definitions[scene.lights[l.id].definition];
          if (def.name.starts_with("tri-colour VASI")) seen.push_back(def.signal);
        }
      }
    }
    ASSERT_EQ(seen.size(), 1U) << "at " << theta_deg << " deg";
    EXPECT_EQ(seen[0], colour) << "at " << theta_deg << " deg: " << to_string(seen[0]);
  }
}

// The beam sampled through every piece of its curve (inside the main curve, between the main and
// 50 % curves, between the 50 % and 10 % curves, beyond) from eyes 100 m and 5 km away on a
// circle around one light: the kernel's intensity is the scalar BeamPattern's.
TEST(Scheduler, KernelBeamMatchesThePatternThroughEveryPiece) {
  Scene s = one_light(180.0);  // at (0, 100 m), shining south
  s.definitions[0].beam.elevation_setting_deg = 2.0;
  const LightDefinition& d = s.definitions[0];
  const LightpointScheduler scheduler(s, side_by_side_channels(1));
  int pieces[4] = {0, 0, 0, 0};
  for (const double distance : {100.0, 5000.0}) {
    for (double h = -20.0; h <= 20.0; h += 0.25) {
      for (const double v : {-3.0, 0.5, 2.0, 6.0, 9.0, 11.0}) {
        FrameConditions f;
        f.sigma = PerMetre(0.0);
        f.threshold = Lux(1e-15);
        // The eye at horizontal angle h and elevation v from the light, looking at it.
        const double east = distance * std::cos(v * kDeg) * std::sin((180.0 + h) * kDeg);
        const double north = 100.0 + distance * std::cos(v * kDeg) * std::cos((180.0 + h) * kDeg);
        const double up = distance * std::sin(v * kDeg);
        f.eye = EyePoint{east, north, up, std::fmod(h + 360.0, 360.0), -v, 0.0};
        const FrameSchedule frame = scheduler.schedule(f);
        const double expected =
            d.intensity.value() *
            beam_fraction(d, 180.0, f.eye.east_m, f.eye.north_m - 100.0, f.eye.up_m);
        const std::vector<ScheduledLight>& lights = frame.channels[0].calligraphic.empty()
                                                        ? frame.channels[0].raster
                                                        : frame.channels[0].calligraphic;
        if (expected <= 0.0) {
          EXPECT_TRUE(lights.empty() || lights[0].intensity_cd <= 1e-3f) << h << " " << v;
          continue;
        }
        ASSERT_EQ(lights.size(), 1u) << h << " " << v;
        EXPECT_NEAR(lights[0].intensity_cd, expected, 2e-5 * d.intensity.value())
            << h << " " << v << " at " << distance << " m";
        const double fraction = expected / d.intensity.value();
        ++pieces[fraction >= 1.0 - 1e-12 ? 0 : fraction > 0.5 ? 1 : fraction > 0.1 ? 2 : 3];
      }
    }
  }
  for (const int n : pieces) EXPECT_GT(n, 10);
}

Scene airport_with_random_lights(int extra, double min_range_m) {
  Scene s = default_scene();
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < extra; ++i) {
    LightPoint p;
    p.id = static_cast<std::uint32_t>(s.lights.size());
    p.definition = static_cast<std::uint32_t>(i % s.definitions.size());
    p.kind = LightKind::other;
    const double r = min_range_m + 3000.0 * u(rng), a = 2 * kPi * u(rng);
    p.east_m = r * std::sin(a), p.north_m = r * std::cos(a), p.up_m = 5 * u(rng);
    p.axis_azimuth_deg = 360.0 * u(rng);
    s.lights.push_back(p);
  }
  return s;
}

void expect_same(const FrameSchedule& a, const FrameSchedule& b) {
  ASSERT_EQ(a.channels.size(), b.channels.size());
  EXPECT_EQ(a.counts.visible, b.counts.visible);
  EXPECT_EQ(a.counts.in_view, b.counts.in_view);
  EXPECT_EQ(a.counts.evaluated, b.counts.evaluated);
  EXPECT_EQ(a.farthest_visible_m, b.farthest_visible_m);
  for (std::size_t c = 0; c < a.channels.size(); ++c) {
    for (const auto& [la, lb] :
         {std::pair{&a.channels[c].raster, &b.channels[c].raster},
          std::pair{&a.channels[c].calligraphic, &b.channels[c].calligraphic}}) {
      ASSERT_EQ(la->size(), lb->size());
      for (std::size_t i = 0; i < la->size(); ++i) {
        // Bit-identical records.
        EXPECT_EQ(std::memcmp(&(*la)[i], &(*lb)[i], sizeof(ScheduledLight)), 0) << i;
      }
    }
  }
}

// Circuits set apart: the touchdown zone at step 3 delivers 5 % (the table's step 3) of what it
// delivers at step 5, light by light; the edge lights, on their own circuit, are unchanged.
TEST(Scheduler, EachCircuitAtItsOwnStep) {
  const Scene scene = default_scene();
  FrameConditions all5 = night_frame(scene, 2400, Metres(300.0));
  FrameConditions tdz3 = all5;
  tdz3.light_steps = parse_circuit_steps("tdz=3", scene.step_groups);
  all5.threshold = tdz3.threshold = Lux(1e-12);  // every light in view drawn, however dim
  const LightpointScheduler scheduler(scene, side_by_side_channels(1));
  const FrameSchedule a = scheduler.schedule(all5), b = scheduler.schedule(tdz3);
  std::map<std::uint32_t, double> at5;
  for (const ChannelLights& c : a.channels) {
    for (const auto* list : {&c.raster, &c.calligraphic}) {
      for (const ScheduledLight& l : *list) at5[l.id] = l.illuminance_lx;
    }
  }
  int tdz = 0, edge = 0;
  for (const ChannelLights& c : b.channels) {
    for (const auto* list : {&c.raster, &c.calligraphic}) {
      for (const ScheduledLight& l : *list) {
        const LightDefinition& d = scene.definitions[l.definition];
        ASSERT_EQ(at5.count(l.id), 1u);
        if (d.name == "touchdown zone") {
          EXPECT_NEAR(l.illuminance_lx / at5[l.id], 0.05, 1e-5) << l.id;
          ++tdz;
        } else {
          EXPECT_EQ(l.illuminance_lx, at5[l.id]) << d.name;
          edge += d.name.find("edge") != std::string::npos;
        }
      }
    }
  }
  EXPECT_GT(tdz, 20);
  EXPECT_GT(edge, 20);
}

TEST(Scheduler, BitIdenticalWhateverTheThreadCount) {
  const Scene scene = airport_with_random_lights(100000, 0.0);
  const FrameConditions f = night_frame(scene, 2400, Metres(300.0));
  SchedulerOptions one, many;
  many.threads = 7;
  const std::vector<Channel> channels = side_by_side_channels(3);
  const FrameSchedule a = LightpointScheduler(scene, channels, one).schedule(f);
  const FrameSchedule b = LightpointScheduler(scene, channels, many).schedule(f);
  EXPECT_GT(a.counts.raster + a.counts.calligraphic, 300);
  expect_same(a, b);
  SchedulerOptions two;
  two.threads = 2;
  expect_same(a, LightpointScheduler(scene, channels, two).schedule(f));
}

TEST(Scheduler, ALightInTheOverlapOfTwoChannelsIsDrawnByExactlyOne) {
  const Scene scene = airport_with_random_lights(20000, 0.0);
  const FrameConditions f = night_frame(scene, 2400, Metres(300.0));
  std::vector<Channel> channels = side_by_side_channels(3, 50.0);
  for (Channel& c : channels) c.horizontal_fov_deg = 70.0;  // 20° of overlap each side
  const FrameSchedule frame = LightpointScheduler(scene, channels).schedule(f);
  std::set<std::uint32_t> seen;
  int overlap = 0;
  for (std::size_t c = 0; c < frame.channels.size(); ++c) {
    for (const auto* list : {&frame.channels[c].raster, &frame.channels[c].calligraphic}) {
      for (const ScheduledLight& l : *list) {
        EXPECT_TRUE(seen.insert(l.id).second) << "light " << l.id << " drawn twice";
        EXPECT_EQ(l.channel, c);
        const LightPoint& lp = scene.lights[l.id];
        const ScreenPoint here = project(channel_basis(f.eye, channels[c]), channels[c], f.eye,
                                         lp.east_m, lp.north_m, lp.up_m);
        EXPECT_NEAR(l.screen_x_px, here.x_px, 0.01);
        EXPECT_NEAR(l.screen_y_px, here.y_px, 0.01);
        // In more than one frustum? Then this channel is the one whose centre it is nearest.
        const LightPoint& p = scene.lights[l.id];
        int inside = 0;
        double best = 1e9;
        std::size_t best_c = 0;
        for (std::size_t k = 0; k < channels.size(); ++k) {
          const ScreenPoint sp = project(channel_basis(f.eye, channels[k]), channels[k], f.eye,
                                         p.east_m, p.north_m, p.up_m);
          if (!sp.inside) continue;
          ++inside;
          if (sp.centrality < best) best = sp.centrality, best_c = k;
        }
        if (inside > 1) ++overlap;
        EXPECT_EQ(best_c, c);
      }
    }
  }
  EXPECT_GE(overlap, 5);
}

TEST(Scheduler, OverBudgetTheLeastSignificantLightsMoveToRaster) {
  const Scene scene = default_scene();
  const FrameConditions f = night_frame(scene, 2400, Metres(0.0));
  std::vector<Channel> channels = side_by_side_channels(1);
  channels[0].calligraphic_budget_s = 40 * 5e-6;  // room for 40 points
  const FrameSchedule frame = LightpointScheduler(scene, channels).schedule(f);
  const ChannelLights& lists = frame.channels[0];
  ASSERT_GT(lists.raster.size() + lists.calligraphic.size(), 40u);
  EXPECT_EQ(lists.calligraphic.size(), 40u);
  EXPECT_LE(lists.calligraphic_estimated_s, channels[0].calligraphic_budget_s + 1e-12);
  EXPECT_EQ(lists.shed_to_raster, static_cast<int>(lists.raster.size()));
  int least_kept = 1000, most_shed = -1000;
  for (const ScheduledLight& l : lists.calligraphic) {
    least_kept = std::min(least_kept, scene.definitions[l.definition].significance);
  }
  for (const ScheduledLight& l : lists.raster) {
    most_shed = std::max(most_shed, scene.definitions[l.definition].significance);
  }
  EXPECT_GE(least_kept, most_shed);
  // A channel without calligraphic capability draws everything raster.
  channels[0].calligraphic = false;
  const FrameSchedule raster_only = LightpointScheduler(scene, channels).schedule(f);
  EXPECT_EQ(raster_only.counts.calligraphic, 0);
  EXPECT_EQ(raster_only.counts.shed_to_raster, 0);
  EXPECT_EQ(raster_only.counts.raster, frame.counts.raster + frame.counts.calligraphic);
}

TEST(Scheduler, RasterOnlyDefinitionsStayRaster) {
  Scene scene = default_scene();
  for (LightDefinition& d : scene.definitions) d.mode = DisplayMode::raster;
  const FrameSchedule frame = LightpointScheduler(scene, side_by_side_channels(1))
                                  .schedule(night_frame(scene, 1800, Metres(0)));
  EXPECT_EQ(frame.counts.calligraphic, 0);
  EXPECT_GT(frame.counts.raster, 0);
}

TEST(Scheduler, FarLightsAreNotEvaluated) {
  const Scene plain = default_scene();
  const Scene far = airport_with_random_lights(200000, 20000.0);
  const FrameConditions f = night_frame(plain, 1200, Metres(1000.0));
  const FrameSchedule a = LightpointScheduler(plain, side_by_side_channels(1)).schedule(f);
  const FrameSchedule b = LightpointScheduler(far, side_by_side_channels(1)).schedule(f);
  // None of the far lights is even evaluated (the grid's cells differ between the two scenes,
  // so the airport lights evaluated may differ by a cell's worth).
  EXPECT_LE(b.counts.evaluated, static_cast<int>(plain.lights.size()));
  EXPECT_EQ(a.counts.visible, b.counts.visible);
  EXPECT_EQ(a.farthest_visible_m, b.farthest_visible_m);
  EXPECT_EQ(b.counts.lights_total, a.counts.lights_total + 200000);
  EXPECT_LT(a.counts.evaluated, a.counts.lights_total);
}

TEST(Scheduler, SequencedFlashersFireInTurn) {
  const Scene scene = default_scene();
  // On the approach 1500 m out, clear of fog, at night.
  FrameConditions f = night_frame(scene, 2400, Metres(1500.0));
  f.sigma = PerMetre(1e-4);
  const LightpointScheduler scheduler(scene, side_by_side_channels(1));
  std::set<std::uint32_t> lit_at_some_time;
  for (int frame_index = 0; frame_index < 30; ++frame_index) {
    f.time_s = frame_index / 60.0;
    const FrameSchedule frame = scheduler.schedule(f);
    int lit = 0;
    for (const ScheduledLight& l : frame.channels[0].raster) {
      if (l.kind == LightKind::approach_flasher) ++lit, lit_at_some_time.insert(l.id);
    }
    for (const ScheduledLight& l : frame.channels[0].calligraphic) {
      if (l.kind == LightKind::approach_flasher) ++lit, lit_at_some_time.insert(l.id);
    }
    EXPECT_LE(lit, 3) << "frame " << frame_index;  // a 20 ms flash every 1/30 s
    EXPECT_GT(frame.counts.flash_off, 0);
  }
  EXPECT_EQ(lit_at_some_time.size(), 15u);  // every ALSF-2 flasher in half a second
}

TEST(Scheduler, RefusesBadInput) {
  const Scene scene = default_scene();
  EXPECT_THROW(LightpointScheduler(scene, {}), std::invalid_argument);
  SchedulerOptions bad;
  bad.threads = 0;
  EXPECT_THROW(LightpointScheduler(scene, side_by_side_channels(1), bad), std::invalid_argument);
  const LightpointScheduler s(scene, side_by_side_channels(1));
  FrameConditions f;
  f.sigma = PerMetre(NAN);
  EXPECT_THROW((void)s.schedule(f), std::invalid_argument);
  f.sigma = PerMetre(0.01);
  f.threshold = Lux(0.0);
  EXPECT_THROW((void)s.schedule(f), std::invalid_argument);
  Scene broken = scene;
  broken.lights[0].definition = 999;
  EXPECT_THROW(LightpointScheduler(broken, side_by_side_channels(1)), std::invalid_argument);
}

}  // namespace
}  // namespace caligo
