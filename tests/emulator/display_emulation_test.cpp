// The emulated display's two halves, and the photometer that reads it.
#include "caligo/emulator/display_emulation.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "caligo/core/conditions.hpp"
#include "caligo/core/scene.hpp"
#include "caligo/core/threshold.hpp"
#include "caligo/emulator/emulator.hpp"
#include "caligo/emulator/verifier.hpp"
#include "caligo/raster/dither.hpp"

namespace caligo::emulator {
namespace {

// Every grey code decodes to the light the dither aimed with: the EOTF at c / 255.
TEST(VideoDecoder, EveryCodeIsTheEotfsLight) {
  raster::DisplayProfile d = raster::default_display();
  d.eotf = raster::Eotf::gamma(2.4, CandelaPerM2(0.5), CandelaPerM2(48.0));
  const VideoDecoder dec(d);
  for (int c = 0; c < 256; ++c) {
    EXPECT_EQ(dec.luminance(static_cast<std::uint8_t>(c)),
              static_cast<float>(d.eotf.luminance(c / 255.0).value()));
  }
  EXPECT_FLOAT_EQ(dec.luminance(0), 0.5f);
  EXPECT_FLOAT_EQ(dec.luminance(255), 48.0f);
}

// Video dithered from a frame with colour decodes, averaged over 16 × 16 patches, back to the
// frame's light and its chromaticity, on a BT.709 and a Display P3 display; and the decoding does
// not depend on the thread count.
TEST(VideoDecoder, DitheredVideoDecodesToItsLightAndColourWhateverTheThreads) {
  for (const Primaries& primaries : {rec709_primaries(), display_p3_primaries()}) {
    raster::DisplayProfile d = raster::default_display();
    d.primaries = primaries;
    const int w = 512, h = 256;
    raster::HdrFrame frame(w, h, 40.0, 20.0);
    // A ramp of grey in the top half, a colour inside both gamuts in the bottom half.
    const Chromaticity colour{0.40, 0.45};
    const raster::Chroma chroma = raster::Chroma::of(colour);
    const std::span<float> cx = frame.chroma_x_for_rows(h / 2, h);
    const std::span<float> cz = frame.chroma_z_for_rows(h / 2, h);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        frame.luminance()[i] = 0.2f + 0.3f * static_cast<float>(x / 16);
        if (y >= h / 2)
          cx[i] = frame.luminance()[i] * chroma.x, cz[i] = frame.luminance()[i] * chroma.z;
      }
    }
    std::vector<std::uint8_t> video(3 * frame.luminance().size());
    raster::dither_to_rgb8(frame, d, 3, video);
    const VideoDecoder dec(d);
    raster::HdrFrame one(w, h, 40.0, 20.0), two = one, five = one;
    dec.decode(video, one, 1);
    dec.decode(video, two, 2);
    dec.decode(video, five, 5);
    EXPECT_TRUE(
        std::equal(one.luminance().begin(), one.luminance().end(), two.luminance().begin()));
    EXPECT_TRUE(
        std::equal(one.luminance().begin(), one.luminance().end(), five.luminance().begin()));
    EXPECT_TRUE(std::equal(one.chroma_x().begin(), one.chroma_x().end(), five.chroma_x().begin()));
    EXPECT_FALSE(one.row_has_colour(0));
    EXPECT_TRUE(one.row_has_colour(h - 1));
    for (int py : {0, h / 2}) {
      for (int px = 0; px < w; px += 16) {
        std::array<double, 3> sum{}, want{};
        for (int y = py; y < py + 16; ++y) {
          for (int x = px; x < px + 16; ++x) {
            const auto got = one.xyz_at(x, y), aimed = frame.xyz_at(x, y);
            for (int k = 0; k < 3; ++k) sum[k] += got[k], want[k] += aimed[k];
          }
        }
        EXPECT_NEAR(sum[1] / want[1], 1.0, 0.01) << "patch at " << px << ", " << py;
        const Chromaticity seen = chromaticity_of({sum[0], sum[1], sum[2]});
        EXPECT_LT(delta_uv(seen, py == 0 ? kD65 : colour), 0.002)
            << "patch at " << px << ", " << py;
      }
    }
    raster::HdrFrame wrong(3, 1, 40.0, 20.0);
    EXPECT_THROW(dec.decode(video, wrong), std::invalid_argument);
    EXPECT_THROW(dec.decode(video, one, 0), std::invalid_argument);
  }
}

// The beam lands where the host aimed it: landing() inverts the projector's geometry (with a
// radial correction) to within the DAC's half-code rounding.
TEST(BeamEmulator, LandingInvertsTheDeflectionMap) {
  calligraphic::CalligraphicProjector p = calligraphic::default_projector();
  p.scale_x = 0.9, p.scale_y = 0.85, p.offset_x = 0.02, p.offset_y = -0.03;
  p.k1 = 0.06, p.k2 = -0.01;
  const int w = 1920, h = 1200;
  const BeamEmulator beam(p, w, h, 60.0, 39.0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(0.0, w), uy(0.0, h);
  for (int i = 0; i < 2000; ++i) {
    const double x = ux(rng), y = uy(rng);
    const auto d = p.deflect(2.0 * x / w - 1.0, 1.0 - 2.0 * y / h);
    ASSERT_TRUE(d.has_value());
    const auto dx = static_cast<std::int16_t>(std::lround(d->x * 32767.0));
    const auto dy = static_cast<std::int16_t>(std::lround(d->y * 32767.0));
    const Landing at = beam.landing(dx, dy);
    // Half a DAC code is 1/65534 of the half-range: under 0.02 px here.
    EXPECT_NEAR(at.x_px, x, 0.03) << i;
    EXPECT_NEAR(at.y_px, y, 0.03) << i;
  }
}

// The beam's energy all reaches the eye: Σ ΔL Ω over the frame is Σ k I t of the dwells, and
// a dwell beyond the frame's edge loses exactly what falls outside.
TEST(BeamEmulator, EveryDwellsEnergyReachesTheFrame) {
  const calligraphic::CalligraphicProjector p = calligraphic::default_projector();
  const BeamEmulator beam(p, 640, 400, 60.0, 39.0);
  const firmware::BeamModel model = beam_model_of(p);
  firmware::BeamSequencer seq(model, 100);
  std::vector<protocol::WirePoint> list;
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> pos(-30000, 30000), code(0, 60000);
  for (int i = 0; i < 50; ++i) {
    list.push_back({static_cast<std::int16_t>(pos(rng)), static_cast<std::int16_t>(pos(rng)),
                    static_cast<std::uint16_t>(code(rng)), false});
  }
  const auto cmds = seq.sequence(list, 2500000);
  raster::HdrFrame frame(640, 400, 60.0, 39.0);
  frame.fill(CandelaPerM2(0.0));
  const BeamFieldReport r = beam.accumulate(cmds, seq, 2.5e-3, frame);
  EXPECT_EQ(r.points, 50u);
  EXPECT_FALSE(r.overrun);
  EXPECT_GT(r.energy_lx, 0.0);
  EXPECT_NEAR(r.landed_lx / r.energy_lx, 1.0, 1e-9);
  EXPECT_NEAR(frame.excess_illuminance(CandelaPerM2(0.0)).value() / r.energy_lx, 1.0, 1e-5);
  // A spot centred on the left edge: half of it lands.
  raster::HdrFrame edge(640, 400, 60.0, 39.0);
  edge.fill(CandelaPerM2(0.0));
  firmware::BeamSequencer one(model, 4);
  const protocol::WirePoint at_edge{-32767, 0, 40000, false};
  const auto c2 = one.sequence(std::span(&at_edge, 1), 2500000);
  const BeamFieldReport half = beam.accumulate(c2, one, 2.5e-3, edge);
  EXPECT_NEAR(half.landed_lx / half.energy_lx, 0.5, 0.01);
}

// The beam follows the scanner's step response: one move from park across a quarter of the
// frame with 20 % overshoot ringing at 300 kHz and decaying in 2 µs, the dwell begun 1.5 µs
// after the slew. Its energy all lands, in the parts of the dwell; their centroid is where the
// residual r(t) = 0.2 e^(-t/τ) cos(2π f t), averaged over the dwell, puts it along the move
// (computed here by its own integral); the ideal scanner's lands on the target.
TEST(BeamEmulator, DwellsFollowTheStepResponse) {
  calligraphic::CalligraphicProjector p = calligraphic::default_projector();
  const double overshoot = 0.2, ring_hz = 300e3, decay_s = 2e-6;
  p.step_response = {overshoot, ring_hz, decay_s};
  const BeamEmulator ringing(p, 640, 400, 60.0, 39.0);
  const BeamEmulator ideal(calligraphic::default_projector(), 640, 400, 60.0, 39.0);
  const firmware::BeamModel model = beam_model_of(p);
  firmware::BeamSequencer seq(model, 4);
  const protocol::WirePoint to{16384, 0, 30000, false};  // a quarter frame right of park
  const auto cmds = seq.sequence(std::span(&to, 1), 2500000);
  const firmware::BeamCommand* lit = nullptr;
  for (const firmware::BeamCommand& c : cmds) {
    if (c.lit) lit = &c;
  }
  ASSERT_NE(lit, nullptr);
  raster::HdrFrame a(640, 400, 60.0, 39.0), b(640, 400, 60.0, 39.0);
  a.fill(CandelaPerM2(0.0)), b.fill(CandelaPerM2(0.0));
  const BeamFieldReport ra = ringing.accumulate(cmds, seq, 2.5e-3, a);
  const BeamFieldReport rb = ideal.accumulate(cmds, seq, 2.5e-3, b);
  EXPECT_EQ(ra.ringing_dwells, 1u);
  EXPECT_EQ(rb.ringing_dwells, 0u);
  EXPECT_NEAR(ra.landed_lx / ra.energy_lx, 1.0, 1e-9);
  const auto centroid_x = [](const raster::HdrFrame& f) {
    double sum = 0.0, sx = 0.0;
    for (int y = 0; y < f.height(); ++y) {
      for (int x = 0; x < f.width(); ++x) {
        const double e = f.at(x, y) * f.pixel_solid_angle(x, y).value();
        sum += e, sx += e * (x + 0.5);
      }
    }
    return sx / sum;
  };
  const Landing park = ideal.landing(0, 0), target = ideal.landing(to.x, to.y);
  // The mean residual over the dwell, by the midpoint rule on 100000 steps.
  const double t0 = lit->settle_ns * 1e-9, dwell = lit->dwell_ns * 1e-9;
  double mean = 0.0;
  constexpr int kSteps = 100000;
  for (int k = 0; k < kSteps; ++k) {
    const double t = t0 + (k + 0.5) * dwell / kSteps;
    mean +=
        overshoot * std::exp(-t / decay_s) * std::cos(2.0 * 3.14159265358979323846 * ring_hz * t);
  }
  mean /= kSteps;
  const double expected = target.x_px + mean * (target.x_px - park.x_px);
  EXPECT_NEAR(centroid_x(b), target.x_px, 0.01);
  EXPECT_GT(std::fabs(expected - target.x_px), 0.5);  // the case is one that shows
  EXPECT_NEAR(centroid_x(a), expected, 0.02 * std::fabs(expected - target.x_px) + 0.01);
}

// The photometer: known lights splatted onto a background come back with their illuminance;
// lights two pixels apart are separated by the joint fit; lights on top of one another are
// reported unresolved rather than split by guess.
TEST(MeasureLights, KnownLightsComeBackAndBlendsAreFlagged) {
  const IcaoThreshold icao;
  raster::HdrFrame dark(400, 200, 30.0, 15.0), lit(400, 200, 30.0, 15.0);
  for (int y = 0; y < 200; ++y) {
    for (int x = 0; x < 400; ++x)
      dark.at(x, y) = lit.at(x, y) = 0.5f + 0.001f * static_cast<float>(y);
  }
  const raster::PointSpreadProfile wide(1.1, 4), narrow(0.45, 2);
  struct Put {
    double x, y, lx;
    const raster::PointSpreadProfile* p;
  };
  const Put put[] = {{50.3, 40.7, 2e-6, &wide},   {120.9, 80.1, 5e-6, &narrow},
                     {200.5, 100.5, 1e-6, &wide}, {202.6, 100.9, 3e-6, &narrow},  // 2 px apart
                     {300.2, 60.2, 2e-6, &wide},  {300.3, 60.25, 2e-6, &wide}};   // on top
  std::vector<DrawnLight> drawn;
  for (std::size_t i = 0; i < std::size(put); ++i) {
    raster::splat(lit, put[i].x, put[i].y, Lux(put[i].lx), *put[i].p);
    DrawnLight d;
    d.id = static_cast<std::uint32_t>(i);
    d.x_px = put[i].x, d.y_px = put[i].y;
    d.sigma_px = put[i].p->sigma_px(), d.radius_px = put[i].p->radius_px();
    drawn.push_back(d);
  }
  const std::vector<LightMeasurement> m = measure_lights(lit, dark, drawn, icao);
  ASSERT_EQ(m.size(), drawn.size());
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_TRUE(m[i].resolved) << i;
    EXPECT_NEAR(m[i].delivered_lx / put[i].lx, 1.0, 2e-3) << i;
    EXPECT_NEAR(m[i].background_cd_m2, 0.5 + 0.001 * std::floor(put[i].y), 0.003) << i;
  }
  EXPECT_EQ(m[2].group, m[3].group);
  EXPECT_FALSE(m[4].resolved);
  EXPECT_FALSE(m[5].resolved);
  EXPECT_FALSE(m[4].seen);
  EXPECT_NEAR((m[4].delivered_lx + m[5].delivered_lx) / 4e-6, 1.0, 2e-3);
  // V_d against the measured background.
  EXPECT_NEAR(m[0].display_visibility,
              m[0].delivered_lx / icao.threshold(CandelaPerM2(m[0].background_cd_m2)).value(),
              1e-12);
  // Bad input: frames of two sizes, NaN under a light, a light with no footprint.
  raster::HdrFrame other(10, 10, 30.0, 15.0);
  EXPECT_THROW(measure_lights(lit, other, drawn, icao), std::invalid_argument);
  raster::HdrFrame nan = lit;
  nan.at(50, 40) = std::nanf("");
  EXPECT_THROW(measure_lights(nan, dark, drawn, icao), std::invalid_argument);
  std::vector<DrawnLight> bad = drawn;
  bad[0].sigma_px = 0.0;
  EXPECT_THROW(measure_lights(lit, dark, bad, icao), std::invalid_argument);
  // A light the firmware cut, sent where light 0 shines: counted, delivering nothing, unseen —
  // and not fitted, so light 0 keeps all of its light.
  std::vector<DrawnLight> with_cut = drawn;
  DrawnLight cut = drawn[0];
  cut.id = 99, cut.cut = true, cut.sigma_px = 0.0;  // no footprint needed: it was not drawn
  with_cut.push_back(cut);
  const std::vector<LightMeasurement> mc = measure_lights(lit, dark, with_cut, icao);
  ASSERT_EQ(mc.size(), with_cut.size());
  EXPECT_TRUE(mc.back().cut);
  EXPECT_FALSE(mc.back().seen);
  EXPECT_EQ(mc.back().delivered_lx, 0.0);
  EXPECT_TRUE(mc[0].resolved);
  EXPECT_NEAR(mc[0].delivered_lx / put[0].lx, 1.0, 2e-3);
}

// Same inputs, bit-identical frames, whatever the decoding threads.
// A laser DAC's field, composited as the DAC draws it, delivers each calligraphic light's energy
// as the calligraphic beam does: the emulator's hybrid frame on the laser display of
// tests/data/laser_display.toml, and the DAC points of the same field (its wire points through
// the display's [dac] model) splatted onto the same lights-off frame, both measured by the
// verifier's photometer fit. (The energies splatted agree to 1e-12; what differs by up to 1.8 % is
// the fit's reading, the DAC's spot chosen by its drive level, the beam's by its current.)
TEST(BeamEmulator, ADacFieldDeliversTheCalligraphicFieldsEnergies) {
  const std::string path = std::string(CALIGO_TEST_DATA_DIR) + "/laser_display.toml";
  std::ifstream file(path);
  const std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const raster::DisplayProfile display = raster::parse_display(text, path);
  const calligraphic::CalligraphicProjector projector = *calligraphic::parse_projector(text, path);
  const calligraphic::DacModel dac = *calligraphic::parse_dac_model(text, path);
  const Scene scene = default_scene();
  const IcaoThreshold icao;
  ConditionInputs in;
  in.rvr = feet(1200.0);
  const Conditions c = resolve_conditions(scene, icao, in);
  const EyePoint eye = eye_on_approach(scene.runway_ends[0], Metres(0.0));
  EmulatorOptions options;
  options.integration_fields = 2;
  const HybridEmulator emu(scene, raster::display_channels(display, 1), display, projector, icao,
                           options);
  const EmulatedFrame f = emu.emulate(c, eye, DrawMode::mixed);
  const ChannelEmulation& ch = f.channels[0];
  ASSERT_GT(ch.calligraphic_lights, 10);
  std::vector<protocol::WirePoint> wire;
  for (const calligraphic::FieldPoint& p : ch.field.points) {
    wire.push_back({p.dac_x, p.dac_y, p.code, false, p.colour.gun});
  }
  const calligraphic::DacFieldConverter conv(dac, emu.projector(DrawMode::mixed));
  std::vector<calligraphic::DacPoint> points;
  const calligraphic::DacFieldReport rep = conv.convert(wire, points);
  EXPECT_EQ(rep.cut, 0u);
  const Channel& geometry = emu.channels()[0];
  const BeamEmulator beam(projector, geometry.width_px, geometry.height_px,
                          geometry.horizontal_fov_deg, geometry.vertical_fov_deg);
  raster::HdrFrame drawn = ch.dark;
  const BeamFieldReport br = beam.accumulate_dac(points, conv, drawn);
  EXPECT_EQ(br.points, rep.lights);
  EXPECT_NEAR(br.energy_lx, rep.energy_lx, 1e-12 * rep.energy_lx);
  const std::vector<LightMeasurement> by_beam =
      measure_lights(ch.composite, ch.dark, ch.lights, icao);
  const std::vector<LightMeasurement> by_dac = measure_lights(drawn, ch.dark, ch.lights, icao);
  int compared = 0;
  double worst = 0.0;
  for (std::size_t k = 0; k < ch.lights.size(); ++k) {
    if (ch.lights[k].path != DisplayPath::calligraphic || !by_beam[k].resolved ||
        !by_dac[k].resolved) {
      continue;
    }
    ++compared;
    const double err = by_dac[k].delivered_lx / by_beam[k].delivered_lx - 1.0;
    worst = std::max(worst, std::abs(err));
    EXPECT_NEAR(err, 0.0, 0.02) << "light " << ch.lights[k].id;
  }
  EXPECT_GE(compared, ch.calligraphic_lights / 2);
  std::printf("%d calligraphic lights compared, worst energy difference %.3f %%\n", compared,
              100.0 * worst);
}

TEST(HybridEmulator, DeterministicWhateverTheThreadCount) {
  const Scene scene = default_scene();
  const IcaoThreshold icao;
  const raster::DisplayProfile display = raster::default_display();
  ConditionInputs in;
  in.rvr = feet(1200.0);
  const Conditions c = resolve_conditions(scene, icao, in);
  const EyePoint eye = eye_on_approach(scene.runway_ends[0], Metres(0.0));
  EmulatorOptions one, two;
  one.threads = 1, two.threads = 2;
  one.integration_fields = two.integration_fields = 2;
  const HybridEmulator a(scene, raster::display_channels(display, 1), display,
                         calligraphic::default_projector(), icao, one);
  const HybridEmulator b(scene, raster::display_channels(display, 1), display,
                         calligraphic::default_projector(), icao, two);
  const EmulatedFrame fa = a.emulate(c, eye, DrawMode::split, 7);
  const EmulatedFrame fb = b.emulate(c, eye, DrawMode::split, 7);
  ASSERT_EQ(fa.channels.size(), 1u);
  const auto la = fa.channels[0].composite.luminance(), lb = fb.channels[0].composite.luminance();
  EXPECT_TRUE(std::equal(la.begin(), la.end(), lb.begin(), lb.end()));
  EXPECT_EQ(fa.channels[0].video, fb.channels[0].video);
  EXPECT_GT(fa.channels[0].raster_lights, 0);
  EXPECT_GT(fa.channels[0].calligraphic_lights, 0);
  EXPECT_EQ(fa.channels[0].firmware_list, 1u);
  EXPECT_THROW(parse_draw_mode("vector"), std::invalid_argument);
  EXPECT_EQ(parse_draw_mode("calligraphic"), DrawMode::calligraphic);
}

}  // namespace
}  // namespace caligo::emulator
