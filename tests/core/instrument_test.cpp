#include "caligo/core/instrument.hpp"

#include "caligo/core/conditions.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace caligo {
namespace {

std::unique_ptr<ThresholdModel> model(const std::string& name) {
  ThresholdOptions o;
  o.calibration_path = std::string(CALIGO_TEST_DATA_DIR) + "/threshold_pilot_tuned.toml";
  o.field_factor = 3.0;
  return make_threshold_model(name, o);
}

class EveryModel : public ::testing::TestWithParam<std::string> {};

// inverse ∘ forward = identity over RVR 50-2000 m, B 1e-4-3e4 cd/m², I 20-30000 cd.
TEST_P(EveryModel, ForwardOfInverseIsIdentity) {
  const auto m = model(GetParam());
  int allard = 0, koschmieder = 0;
  for (double rvr = 50.0; rvr <= 2000.0 * (1 + 1e-12); rvr *= std::pow(40.0, 1.0 / 12)) {
    for (double b = 1e-4; b <= 3e4 * (1 + 1e-12); b *= std::pow(3e8, 1.0 / 12)) {
      for (double i = 20.0; i <= 30000.0 * (1 + 1e-12); i *= std::pow(1500.0, 1.0 / 8)) {
        const ExtinctionSetting s =
            extinction_for_rvr(Metres(rvr), CandelaPerM2(b), Candela(i), *m);
        const RvrReading r = instrument_rvr(s.sigma, CandelaPerM2(b), Candela(i), *m);
        ASSERT_NEAR(r.rvr.value() / rvr, 1.0, 1e-9) << "RVR=" << rvr << " B=" << b << " I=" << i;
        ASSERT_EQ(r.governing, s.governing) << "RVR=" << rvr << " B=" << b << " I=" << i;
        (s.governing == GoverningLaw::allard ? allard : koschmieder)++;
      }
    }
  }
  // The sweep must exercise both laws, or it proves half of what it claims.
  EXPECT_GT(allard, 0);
  EXPECT_GT(koschmieder, 0);
}

TEST_P(EveryModel, InverseOfForwardIsIdentity) {
  const auto m = model(GetParam());
  for (double sigma = 1e-4; sigma <= 1.0; sigma *= 1.5) {
    for (double b : {1e-4, 1e-2, 1.0, 30.0, 1e3, 3e4}) {
      for (double i : {20.0, 500.0, 30000.0}) {
        const RvrReading r = instrument_rvr(PerMetre(sigma), CandelaPerM2(b), Candela(i), *m);
        const ExtinctionSetting s = extinction_for_rvr(r.rvr, CandelaPerM2(b), Candela(i), *m);
        ASSERT_NEAR(s.sigma.value() / sigma, 1.0, 1e-9) << "sigma=" << sigma << " B=" << b;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Models, EveryModel,
                         ::testing::Values("faa", "icao", "custom", "blackwell"));

TEST(Instrument, ForwardNamesTheGoverningLaw) {
  const IcaoThreshold icao;
  // Night, 10000 cd, MOR 400 m: lights seen to 1208.92 m, Allard governs.
  const RvrReading night = instrument_rvr(extinction_from_mor(Metres(400.0)), CandelaPerM2(1e-3),
                                          Candela(10000.0), icao);
  EXPECT_EQ(night.governing, GoverningLaw::allard);
  EXPECT_NEAR(night.rvr.value(), 1208.92, 0.005);
  EXPECT_NEAR(night.koschmieder.value(), 400.0, 1e-9);
  // Bright day, dim lights: Koschmieder governs and RVR = MOR.
  const RvrReading day =
      instrument_rvr(extinction_from_mor(Metres(1500.0)), CandelaPerM2(3e4), Candela(20.0), icao);
  EXPECT_EQ(day.governing, GoverningLaw::koschmieder);
  EXPECT_NEAR(day.rvr.value(), 1500.0, 1e-9);
}

TEST(Instrument, FaaKoschmiederCutOffIsAnOptionOffByDefault) {
  const FaaThreshold faa;
  const PerMetre sigma = extinction_from_mor(Metres(1000.0));
  const CandelaPerM2 dusk = foot_lamberts(1.9);
  const RvrReading plain = instrument_rvr(sigma, dusk, Candela(20.0), faa);
  EXPECT_EQ(plain.governing, GoverningLaw::koschmieder);
  EXPECT_NEAR(plain.rvr.value(), 1000.0, 1e-9);

  InstrumentOptions cut;
  cut.koschmieder_cutoff_enabled = true;
  const RvrReading cutoff = instrument_rvr(sigma, dusk, Candela(20.0), faa, cut);
  EXPECT_EQ(cutoff.koschmieder.value(), 0.0);
  EXPECT_EQ(cutoff.governing, GoverningLaw::allard);
  // The discontinuity the paper warns of: 1000 m just above 2 fL, the lights' 649 m just below.
  EXPECT_NEAR(cutoff.rvr.value(), allard_range(Candela(20.0), sigma, faa.threshold(dusk)).value(),
              1e-9);
  EXPECT_LT(cutoff.rvr.value(), 700.0);
  // Above 2 fL the rule does nothing.
  EXPECT_NEAR(instrument_rvr(sigma, foot_lamberts(2.1), Candela(20.0), faa, cut).rvr.value(),
              1000.0, 1e-9);
}

TEST(Instrument, InverseWithCutOffNeedsLightsThatReach) {
  const FaaThreshold faa;
  InstrumentOptions cut;
  cut.koschmieder_cutoff_enabled = true;
  // 20 cd against 6.8e-6 lx reach at most sqrt(20/6.8e-6) = 1715 m in clear air.
  EXPECT_THROW((void)extinction_for_rvr(Metres(1800.0), CandelaPerM2(1.0), Candela(20.0), faa, cut),
               std::domain_error);
  const ExtinctionSetting s =
      extinction_for_rvr(Metres(1000.0), CandelaPerM2(1.0), Candela(20.0), faa, cut);
  EXPECT_EQ(s.governing, GoverningLaw::allard);
  EXPECT_NEAR(instrument_rvr(s.sigma, CandelaPerM2(1.0), Candela(20.0), faa, cut).rvr.value(),
              1000.0, 1e-6);
}

// The paper's user-acceptance lesson: at a fixed RVR, a brighter light step raises sigma while
// Allard governs (the lights get brighter, not visible further) and leaves sigma alone while
// Koschmieder governs.
TEST(Instrument, RaisingTheLightStepRaisesSigmaOnlyWhenAllardGoverns) {
  const IcaoThreshold icao;
  double last = 0.0;
  for (int step = 1; step <= 5; ++step) {
    const Candela i = intensity_at_step(Candela(10000.0), step);
    const ExtinctionSetting s = extinction_for_rvr(Metres(500.0), CandelaPerM2(1e-3), i, icao);
    ASSERT_EQ(s.governing, GoverningLaw::allard) << "step " << step;
    EXPECT_GT(s.sigma.value(), last) << "step " << step;
    last = s.sigma.value();
    EXPECT_NEAR(instrument_rvr(s.sigma, CandelaPerM2(1e-3), i, icao).rvr.value(), 500.0, 1e-7);
  }
  const FaaThreshold faa;
  const ExtinctionSetting first = extinction_for_rvr(Metres(2000.0), CandelaPerM2(3e4),
                                                     intensity_at_step(Candela(1e4), 1), faa);
  for (int step = 1; step <= 5; ++step) {
    const ExtinctionSetting s = extinction_for_rvr(Metres(2000.0), CandelaPerM2(3e4),
                                                   intensity_at_step(Candela(1e4), step), faa);
    ASSERT_EQ(s.governing, GoverningLaw::koschmieder) << "step " << step;
    EXPECT_EQ(s.sigma.value(), first.sigma.value()) << "step " << step;
  }
}

TEST(Instrument, RefusesBadInput) {
  const IcaoThreshold icao;
  EXPECT_THROW((void)instrument_rvr(PerMetre(0.0), CandelaPerM2(1.0), Candela(1.0), icao),
               std::invalid_argument);
  EXPECT_THROW((void)instrument_rvr(PerMetre(0.01), CandelaPerM2(NAN), Candela(1.0), icao),
               std::invalid_argument);
  EXPECT_THROW((void)extinction_for_rvr(Metres(-5.0), CandelaPerM2(1.0), Candela(1.0), icao),
               std::invalid_argument);
  EXPECT_THROW((void)extinction_for_rvr(Metres(500.0), CandelaPerM2(1.0), Candela(0.0), icao),
               std::invalid_argument);
}

TEST(LightSteps, DefaultTableIsFivePercentagesOfMaximum) {
  EXPECT_DOUBLE_EQ(intensity_at_step(Candela(10000.0), 5).value(), 10000.0);
  EXPECT_DOUBLE_EQ(intensity_at_step(Candela(10000.0), 4).value(), 2500.0);
  EXPECT_DOUBLE_EQ(intensity_at_step(Candela(10000.0), 3).value(), 500.0);
  EXPECT_DOUBLE_EQ(intensity_at_step(Candela(10000.0), 2).value(), 100.0);
  EXPECT_DOUBLE_EQ(intensity_at_step(Candela(10000.0), 1).value(), 20.0);
  EXPECT_THROW((void)intensity_at_step(Candela(10000.0), 0), std::invalid_argument);
  EXPECT_THROW((void)intensity_at_step(Candela(10000.0), 6), std::invalid_argument);
  LightStepTable bad;
  bad.fraction_of_max = {0.1, 0.05, 0.2, 0.5, 1.0};
  EXPECT_THROW((void)intensity_at_step(Candela(1.0), 3, bad), std::invalid_argument);
}

// --- Reporting ---

std::string faa(double ft) {
  return report_rvr(feet(ft), ReportingRules::faa).text;
}
std::string legacy(double ft) {
  return report_rvr(feet(ft), ReportingRules::faa_legacy).text;
}
std::string icao(double m) {
  return report_rvr(Metres(m), ReportingRules::icao).text;
}

TEST(Reporting, FaaIncrementsAndLimits) {
  EXPECT_EQ(faa(50), "M0100FT");
  EXPECT_EQ(faa(100), "0100FT");
  EXPECT_EQ(faa(790), "0700FT");
  EXPECT_EQ(faa(800), "0800FT");
  EXPECT_EQ(faa(990), "0800FT");
  EXPECT_EQ(faa(1000), "1000FT");
  EXPECT_EQ(faa(1199), "1000FT");
  EXPECT_EQ(faa(2400), "2400FT");
  EXPECT_EQ(faa(2400 * (1 - 1e-12)), "2400FT");  // rounding error does not cost a step
  EXPECT_EQ(faa(3000), "3000FT");
  EXPECT_EQ(faa(3400), "3000FT");
  EXPECT_EQ(faa(3500), "3500FT");
  EXPECT_EQ(faa(5999), "5500FT");
  EXPECT_EQ(faa(6000), "6000FT");
  EXPECT_EQ(faa(6100), "P6000FT");
  EXPECT_EQ(report_rvr(Metres(INFINITY), ReportingRules::faa).text, "P6000FT");
}

TEST(Reporting, FaaLegacyEquipment) {
  EXPECT_EQ(legacy(500), "M0600FT");
  EXPECT_EQ(legacy(700), "0600FT");
  EXPECT_EQ(legacy(1900), "1800FT");
}

TEST(Reporting, IcaoIncrementsAndLimits) {
  EXPECT_EQ(icao(30), "M0050");
  EXPECT_EQ(icao(50), "0050");
  EXPECT_EQ(icao(390), "0375");
  EXPECT_EQ(icao(430), "0400");
  EXPECT_EQ(icao(799), "0750");
  EXPECT_EQ(icao(1000), "1000");
  EXPECT_EQ(icao(1050), "1000");
  EXPECT_EQ(icao(2000), "2000");
  EXPECT_EQ(icao(2500), "P2000");
  const ReportedRvr r = report_rvr(Metres(1050.0), ReportingRules::icao);
  EXPECT_EQ(r.value, 1000);
  EXPECT_FALSE(r.in_feet);
  EXPECT_EQ(r.value_m.value(), 1000.0);
}

TEST(Reporting, MetarGroups) {
  EXPECT_EQ(metar_rvr_group("28L", report_rvr(feet(2400), ReportingRules::faa)), "R28L/2400FT");
  EXPECT_EQ(metar_rvr_group("27", report_rvr(feet(500), ReportingRules::faa_legacy)),
            "R27/M0600FT");
  EXPECT_EQ(metar_rvr_group("36", report_rvr(feet(6500), ReportingRules::faa)), "R36/P6000FT");
  EXPECT_EQ(metar_rvr_group("08", report_rvr(Metres(1000), ReportingRules::icao)), "R08/1000");
  EXPECT_EQ(metar_rvr_group("08", report_rvr(Metres(20), ReportingRules::icao)), "R08/M0050");
  EXPECT_EQ(metar_rvr_group("08", report_rvr(Metres(3000), ReportingRules::icao)), "R08/P2000");
  for (const char* bad : {"", "8", "00", "37", "28X", "28LL", "2L"}) {
    EXPECT_THROW((void)metar_rvr_group(bad, report_rvr(Metres(1000), ReportingRules::icao)),
                 std::invalid_argument)
        << bad;
  }
  EXPECT_EQ(parse_reporting_rules("faa-legacy"), ReportingRules::faa_legacy);
  EXPECT_THROW((void)parse_reporting_rules("nws"), std::invalid_argument);
}

}  // namespace
}  // namespace caligo

namespace caligo {
namespace {

TEST(CircuitSteps, ParsedByTheScenesCircuitNames) {
  const std::vector<std::string> names{"edge", "approach", "reil", "centreline", "tdz"};
  const CircuitSteps five = parse_circuit_steps("5", names);
  EXPECT_TRUE(five.uniform());
  EXPECT_EQ(five.of(0), 5);
  EXPECT_EQ(five.of(63), 5);
  const CircuitSteps tower = parse_circuit_steps("approach=5,edge=4,centreline=3,tdz=3", names);
  EXPECT_FALSE(tower.uniform());
  EXPECT_EQ(tower.of(0), 4);
  EXPECT_EQ(tower.of(1), 5);
  EXPECT_EQ(tower.of(2), 5);  // REIL: not named, at `all`
  EXPECT_EQ(tower.of(3), 3);
  EXPECT_EQ(tower.of(4), 3);
  const CircuitSteps low = parse_circuit_steps("edge=4,2,40=1", names);
  EXPECT_EQ(low.all, 2);
  EXPECT_EQ(low.of(0), 4);
  EXPECT_EQ(low.of(1), 2);
  EXPECT_EQ(low.of(40), 1);
  for (const char* bad :
       {"", "6", "edge=6", "edge=", "taxiway=3", "64=2", "edge=4,,tdz=3", "=3", "edge=44"}) {
    EXPECT_THROW(parse_circuit_steps(bad, names), std::invalid_argument) << bad;
  }
  try {
    parse_circuit_steps("taxiway=3", names);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no circuit 'taxiway'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("centreline"), std::string::npos) << e.what();
  }
}

// The RVR instrument sees the edge lights at the edge circuit's step: edge at step 4 (25 %) is
// the instrument's light at a quarter of the rating; another circuit's step changes nothing.
TEST(CircuitSteps, TheInstrumentReadsTheEdgeCircuit) {
  const Scene scene = default_scene();
  const auto threshold = model("icao");
  ConditionInputs in;
  in.light_steps = parse_circuit_steps("edge=4", scene.step_groups);
  const Conditions edge4 = resolve_conditions(scene, *threshold, in);
  in.light_steps = parse_circuit_steps("tdz=1,approach=2", scene.step_groups);
  const Conditions others = resolve_conditions(scene, *threshold, in);
  const RunwayEnd& end = scene.runway_ends[0];
  const double rating = scene.definitions[*end.edge_definition].intensity.value();
  EXPECT_DOUBLE_EQ(edge4.instrument_intensity.value(), 0.25 * rating);
  EXPECT_DOUBLE_EQ(others.instrument_intensity.value(), rating);
}

// A host that gives the MOR (a meteorological visibility) instead of an RVR: the conditions
// render sigma = -ln(0.05)/MOR, report the RVR the instrument reads in it, and asking for that
// RVR gives the same atmosphere back.
TEST(Conditions, AMorGivesTheAtmosphereAndTheRvrTheInstrumentReadsInIt) {
  const Scene scene = default_scene();
  const IcaoThreshold icao;
  ConditionInputs in;
  in.mor = Metres(300.0);
  const Conditions c = resolve_conditions(scene, icao, in);
  EXPECT_NEAR(c.extinction.sigma.value(), -std::log(0.05) / 300.0, 1e-15);
  const RvrReading r =
      instrument_rvr(c.extinction.sigma, c.background, c.instrument_intensity, icao);
  EXPECT_DOUBLE_EQ(c.rvr.value(), r.rvr.value());
  EXPECT_GT(c.rvr.value(), 300.0);  // at night the lights see further than the MOR
  ConditionInputs back;
  back.rvr = c.rvr;
  const Conditions again = resolve_conditions(scene, icao, back);
  EXPECT_NEAR(again.extinction.sigma.value(), c.extinction.sigma.value(), 1e-9);
  EXPECT_NEAR(again.extinction.mor.value(), 300.0, 1e-6);
  EXPECT_EQ(again.extinction.governing, c.extinction.governing);
  in.mor = Metres(0.0);
  EXPECT_THROW(resolve_conditions(scene, icao, in), std::invalid_argument);
}

}  // namespace
}  // namespace caligo
