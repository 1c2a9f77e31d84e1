// The field → DAC points conversion against fields worked out by hand from the model's rules
// (calligraphic/dac.hpp): settle points by step, repeated lit points, the drive quantised to the
// DAC's bits, padding at park, the blanking delay, the cut at the field's end.
#include "caligo/calligraphic/dac.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

namespace caligo::calligraphic {
namespace {

// 1000 points/s, 100 fields/s: 10 points a field; a step of d (full scale 2) settles in d
// points; 8 bits; one point at full drive carries e1 = 0.1 lx · 100 / 1000 = 0.01 lx.
DacModel small_dac() {
  DacModel m;
  m.point_rate_pps = 1000.0;
  m.field_rate_hz = 100.0;
  m.intensity_bits = 8;
  m.peak_illuminance_lx = 0.1;
  m.scanner_settle = {{0.0, 0.0}, {2.0, 2e-3}};
  m.blanking_delay_s = 0.0;
  return m;
}

protocol::WirePoint lit(std::int16_t x, std::int16_t y, std::uint16_t code) {
  protocol::WirePoint p;
  p.x = x, p.y = y, p.code = code;
  return p;
}

TEST(DacField, AFieldWorkedOutByHand) {
  const CalligraphicProjector projector = default_projector();
  const DacFieldConverter conv(small_dac(), projector);
  const IntensityEncoding enc = projector.encoding();
  // A: 1.5 e1 at (32767, 0): a step of 1 from park (1 settle point), 2 lit points at 0.75 of
  // full, the 8-bit level round(191.25) = 191. B: 0.4 e1 a step of 1 below A: 1 settle point,
  // 1 lit point at 102. Then park: 10 - 5 = 5 points.
  const protocol::WirePoint field[] = {lit(32767, 0, enc.encode(0.015)),
                                       lit(32767, -32767, enc.encode(0.004))};
  std::vector<DacPoint> out;
  const DacFieldReport rep = conv.convert(field, out);
  const std::uint16_t a = 191 * 257, b = 102 * 257;
  const std::vector<DacPoint> want = {{32767, 0, 0, 0, 0, 0},      {32767, 0, a, a, a, a},
                                      {32767, 0, a, a, a, a},      {32767, -32767, 0, 0, 0, 0},
                                      {32767, -32767, b, b, b, b}, {0, 0, 0, 0, 0, 0},
                                      {0, 0, 0, 0, 0, 0},          {0, 0, 0, 0, 0, 0},
                                      {0, 0, 0, 0, 0, 0},          {0, 0, 0, 0, 0, 0}};
  ASSERT_EQ(out.size(), want.size());
  for (std::size_t k = 0; k < want.size(); ++k) EXPECT_EQ(out[k], want[k]) << k;
  EXPECT_EQ(rep.lights, 2u);
  EXPECT_EQ(rep.cut, 0u);
  EXPECT_EQ(rep.lit_points, 3u);
  EXPECT_EQ(rep.settle_points, 2u);
  EXPECT_EQ(rep.pad_points, 5u);
  EXPECT_DOUBLE_EQ(rep.field_s, 0.01);
  // Delivered: A 2 · 0.01 · 191/255, B 0.01 · 102/255; the worst error is A's or B's.
  const double ea = 0.02 * 191.0 / 255.0, eb = 0.01 * 102.0 / 255.0;
  EXPECT_NEAR(rep.energy_lx, ea + eb, 1e-15);
  const double err_a = ea / enc.energy(field[0].code) - 1.0;
  const double err_b = eb / enc.energy(field[1].code) - 1.0;
  EXPECT_NEAR(rep.worst_energy_error, std::abs(err_a) > std::abs(err_b) ? err_a : err_b, 1e-12);
  EXPECT_EQ(rep.worst_point, std::abs(err_a) > std::abs(err_b) ? 0u : 1u);  // the field's index
  EXPECT_NEAR(conv.energy(out[1]) * 2.0, ea, 1e-15);
}

// The drive goes out delay points ahead of the positions, around the field.
TEST(DacField, TheBlankingDelayShiftsTheDriveAroundTheField) {
  DacModel m = small_dac();
  const CalligraphicProjector projector = default_projector();
  const IntensityEncoding enc = projector.encoding();
  const protocol::WirePoint field[] = {lit(32767, 0, enc.encode(0.015)),
                                       lit(32767, -32767, enc.encode(0.004))};
  std::vector<DacPoint> plain, delayed;
  DacFieldConverter(m, projector).convert(field, plain);
  m.blanking_delay_s = 2e-3;  // 2 points
  DacFieldConverter(m, projector).convert(field, delayed);
  ASSERT_EQ(plain.size(), delayed.size());
  for (std::size_t k = 0; k < plain.size(); ++k) {
    EXPECT_EQ(delayed[k].x, plain[k].x) << k;
    EXPECT_EQ(delayed[k].y, plain[k].y) << k;
    const DacPoint& ahead = plain[(k + 2) % plain.size()];
    EXPECT_EQ(delayed[k].r, ahead.r) << k;
    EXPECT_EQ(delayed[k].i, ahead.i) << k;
  }
}

// Lights past the field's points are cut (counted), leaving the way back to park.
TEST(DacField, LightsPastTheFieldAreCutAndCounted) {
  const CalligraphicProjector projector = default_projector();
  const IntensityEncoding enc = projector.encoding();
  // Each light: 1 settle point and 3 lit points (2.5 e1); the third would end at point 12.
  const std::uint16_t c = enc.encode(0.025);
  const protocol::WirePoint field[] = {lit(32767, 0, c), lit(32767, -32767, c), lit(0, -32767, c)};
  std::vector<DacPoint> out;
  const DacFieldReport rep = DacFieldConverter(small_dac(), projector).convert(field, out);
  EXPECT_EQ(rep.lights, 2u);
  EXPECT_EQ(rep.cut, 1u);
  // 4 + 4 points, and the step home from (32767, -32767) is 1 point: 9 <= 10.
  EXPECT_EQ(rep.pad_points, 2u);
  EXPECT_EQ(out.size(), 10u);
}

// A light whose energy would take more points than any field has (a dim laser): cut, counted,
// and no integer overflows on the way (UBSan would say so).
TEST(DacField, AnEnergyBeyondAnyFieldIsCut) {
  const CalligraphicProjector projector = default_projector();
  DacModel m = small_dac();
  m.peak_illuminance_lx = 1e-12;  // e1 = 1e-13 lx: the brightest code is ~1e16 points
  const protocol::WirePoint p = lit(100, 100, protocol::kMaxCode);
  std::vector<DacPoint> out;
  const DacFieldReport rep = DacFieldConverter(m, projector).convert(std::span(&p, 1), out);
  EXPECT_EQ(rep.cut, 1u);
  EXPECT_EQ(rep.lights, 0u);
  EXPECT_EQ(rep.pad_points, 10u);
}

// A coloured light on lasers with primaries: the white-equivalent energy E / s runs the drive,
// and what the red laser alone delivers is the light's energy within the DAC's step.
TEST(DacField, AColouredLightDeliversItsLuminanceEnergy) {
  CalligraphicProjector projector = default_projector();
  projector.primaries = rec709_primaries();
  DacModel m = small_dac();
  m.intensity_bits = 16;
  m.peak_illuminance_lx = 1.0;  // e1 = 0.1 lx
  const DacFieldConverter conv(m, projector);
  const IntensityEncoding enc = projector.encoding();
  protocol::WirePoint p = lit(1000, 2000, enc.encode(0.05));
  p.gun = {65535, 0, 0};
  std::vector<DacPoint> out;
  const DacFieldReport rep = conv.convert(std::span(&p, 1), out);
  const double w_red = projector.gun_luminance()[0];  // 0.2126 for Rec. 709
  EXPECT_NEAR(w_red, 0.2126, 1e-4);
  // 0.05 / 0.2126 = 0.235 lx white-equivalent: 3 points at 0.784.
  EXPECT_EQ(rep.lit_points, 3u);
  double sum = 0.0;
  for (const DacPoint& d : out) {
    EXPECT_EQ(d.g, 0);
    EXPECT_EQ(d.b, 0);
    sum += conv.energy(d);
  }
  EXPECT_NEAR(sum / enc.energy(p.code), 1.0, 0.5 / (0.784 * 65535.0) + 1e-9);
  EXPECT_NEAR(rep.energy_lx, sum, 1e-15);
}

// Over the calligraphic projector's whole range, every light's energy on a 16-bit DAC within
// half a DAC step of its level (the error the report gives), the points per light the fewest.
TEST(DacField, SixteenBitsCarryEveryEnergyWithinHalfAStep) {
  const CalligraphicProjector projector = default_projector();
  const DacModel m = default_dac_model();
  const DacFieldConverter conv(m, projector);
  const IntensityEncoding enc = projector.encoding();
  std::vector<DacPoint> out;
  for (double e = projector.min_energy(); e <= projector.max_energy(); e *= 1.1) {
    const protocol::WirePoint p = lit(0, 0, enc.encode(e));
    const DacFieldReport rep = conv.convert(std::span(&p, 1), out);
    const double want = enc.energy(p.code);
    const double n = std::ceil(want / m.point_energy() - 1e-12);
    EXPECT_EQ(rep.lit_points, static_cast<std::size_t>(n)) << e;
    const double level = want / (n * m.point_energy());
    EXPECT_LE(std::abs(rep.worst_energy_error), 0.5 / (level * 65535.0) + 1e-12) << e;
  }
}

TEST(DacModelFile, DefaultAndErrorsNameTheLine) {
  const DacModel m = default_dac_model();
  EXPECT_EQ(m.points_per_field(), 500u);
  EXPECT_EQ(m.blanking_delay_points(), 3u);
  EXPECT_EQ(m.settle_points(0.0), 0u);
  EXPECT_EQ(m.settle_points(2.0), 18u);  // 600 us at 30 000 points/s
  EXPECT_EQ(m.settle_points(0.01), 1u);  // 33 us: within the table's rounding of one point
  EXPECT_EQ(parse_dac_model("name = \"x\"\n", "f.toml"), std::nullopt);
  const auto error_of = [](const std::string& text) {
    try {
      (void)parse_dac_model(text, "laser.toml");
    } catch (const ProjectorError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("[dac]\npoint_rate_pps = -5\n").find("laser.toml:2: key 'point_rate_pps'"),
            std::string::npos)
      << error_of("[dac]\npoint_rate_pps = -5\n");
  EXPECT_NE(error_of("[dac]\nbeam = 1\n").find("'beam' is not part of the format"),
            std::string::npos);
  EXPECT_NE(error_of("[dac]\nscale = [1.0]\n").find("must be [x, y]"), std::string::npos);
  EXPECT_NE(error_of("[dac]\nfield_rate_hz = 50000\n").find("field_rate_hz"), std::string::npos);
  EXPECT_NE(error_of("[dac]\nscanner_settle = [[0.1, 0.0], [1.0, 1e-4]]\n").find("step 0"),
            std::string::npos);
}

}  // namespace
}  // namespace caligo::calligraphic
