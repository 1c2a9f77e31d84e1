// Light overrides (the light-property tool's file) and the threshold calibration's writer: the
// scene they give, their errors, and the exact round trip both files promise.
#include "caligo/core/light_overrides.hpp"

#include <limits>

#include <gtest/gtest.h>

#include "caligo/core/threshold.hpp"

namespace caligo {
namespace {

const LightDefinition& definition_of(const Scene& s, const LightPoint& l) {
  return s.definitions.at(l.definition);
}

TEST(LightOverrides, AKindsPropertiesReachEveryLightOfItAndNoOther) {
  const Scene scene = default_scene();
  LightOverrides o;
  o.by_kind[LightKind::edge].intensity_cd = 20000.0;
  o.by_kind[LightKind::edge].beam_horizontal_deg = 12.0;
  const Scene out = apply_light_overrides(scene, o);
  ASSERT_EQ(out.lights.size(), scene.lights.size());
  int edges = 0;
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const LightDefinition& was = definition_of(scene, scene.lights[i]);
    const LightDefinition& now = definition_of(out, out.lights[i]);
    EXPECT_EQ(out.lights[i].id, scene.lights[i].id);
    if (scene.lights[i].kind == LightKind::edge) {
      ++edges;
      EXPECT_EQ(now.intensity.value(), 20000.0);
      EXPECT_EQ(now.beam.main_horizontal_deg, 12.0);
      // The 50 % and 10 % curves scale with the main beam; the vertical stays.
      const double k = 12.0 / was.beam.main_horizontal_deg;
      EXPECT_DOUBLE_EQ(now.beam.half_horizontal_deg, was.beam.half_horizontal_deg * k);
      EXPECT_DOUBLE_EQ(now.beam.tenth_horizontal_deg, was.beam.tenth_horizontal_deg * k);
      EXPECT_EQ(now.beam.main_vertical_deg, was.beam.main_vertical_deg);
      EXPECT_EQ(now.lens_diameter.value(), was.lens_diameter.value());
    } else {
      EXPECT_EQ(out.lights[i].definition, scene.lights[i].definition);
    }
  }
  EXPECT_GT(edges, 10);
  // The RVR instrument assumes the refined edge rating.
  for (const RunwayEnd& e : out.runway_ends) {
    if (e.edge_definition) {
      EXPECT_EQ(out.definitions.at(*e.edge_definition).intensity.value(), 20000.0);
    }
  }
  // Lights that shared a definition share the refined one: one more definition per original.
  EXPECT_LT(out.definitions.size(), scene.definitions.size() + 4);
}

TEST(LightOverrides, ALightsOwnPropertiesGoOverItsKinds) {
  const Scene scene = default_scene();
  std::uint32_t id = 0;
  for (const LightPoint& l : scene.lights) {
    if (l.kind == LightKind::edge) id = l.id;
  }
  LightOverrides o;
  o.by_kind[LightKind::edge].intensity_cd = 20000.0;
  o.by_id[id].intensity_cd = 5000.0;
  const Scene out = apply_light_overrides(scene, o);
  for (const LightPoint& l : out.lights) {
    if (l.kind != LightKind::edge) continue;
    EXPECT_EQ(definition_of(out, l).intensity.value(), l.id == id ? 5000.0 : 20000.0);
  }
  LightOverrides missing;
  missing.by_id[4000000000u].intensity_cd = 1.0;
  EXPECT_THROW((void)apply_light_overrides(scene, missing), std::invalid_argument);
}

constexpr const char* kFile = R"(format = "caligo.light-overrides"
version = 1

[history]
baseline = "scene default"
author = "a \"quoted\" name"
time = "2026-12-16T12:00:00Z"
changes = [
  "edge: intensity_cd 10000 -> 20000",
  "light 7: lens_diameter_m 0.2 -> 0.25",
]

[kind.centreline]
beam_vertical_deg = 4.25

[kind.edge]
intensity_cd = 20000.0
lens_diameter_m = 0.3

[[light]]
id = 7
lens_diameter_m = 0.25
)";

TEST(LightOverrides, ParseThenWriteGivesTheSameBytes) {
  const LightOverrides o = parse_light_overrides(kFile, "t.toml");
  EXPECT_EQ(o.by_kind.at(LightKind::edge).intensity_cd, 20000.0);
  EXPECT_EQ(o.by_kind.at(LightKind::centreline).beam_vertical_deg, 4.25);
  EXPECT_EQ(o.by_id.at(7).lens_diameter_m, 0.25);
  EXPECT_EQ(o.history.author, "a \"quoted\" name");
  ASSERT_EQ(o.history.changes.size(), 2u);
  EXPECT_EQ(light_overrides_toml(o), kFile);
}

void expect_error(const std::string& text, const char* message) {
  try {
    (void)parse_light_overrides(text, "bad.toml");
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const LightOverridesError& e) {
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
  }
}

TEST(LightOverrides, RefusesBadFilesNamingFileLineAndKey) {
  const std::string head = "format = \"caligo.light-overrides\"\nversion = 1\n";
  expect_error(head + "[kind.edge]\nintensity = 5\n", "bad.toml:4: key 'intensity' is not part");
  expect_error(head + "[kind.edge]\nintensity_cd = -5\n",
               "bad.toml:4: key 'intensity_cd' must lie");
  expect_error(head + "[kind.runway]\nintensity_cd = 5\n", "bad.toml:3:");
  expect_error(head + "[[light]]\nid = 1.5\n", "bad.toml:4: key 'id' must be a light id");
  expect_error(head + "[[light]]\nid = 1\n[[light]]\nid = 1\n", "key 'id' is given twice");
  expect_error(head + "[history]\nchanges = [1]\n", "key 'changes' must be an array of strings");
  expect_error("format = \"caligo.scene\"\nversion = 1\n", "bad.toml:1: key 'format' must be");
}

TEST(ThresholdCalibration, ParseThenWriteGivesTheSameBytesWithItsHistory) {
  const std::string file = R"toml(format = "caligo.threshold-calibration"
version = 1
label = "site X"

[history]
baseline = "icao sampled at log10 B = -4..4 cd/m2"
author = "test"
time = "2026-12-16T12:00:00Z"
changes = [
  "point 4: (0, -5.3) -> (0, -5.2)",
]

[[point]]
log10_background_cd_m2 = -4.0
log10_threshold_lx = -6.096910013008056

[[point]]
log10_background_cd_m2 = 0.0
log10_threshold_lx = -5.2

[[point]]
log10_background_cd_m2 = 3.5
log10_threshold_lx = -3.1e-1
)toml";
  const CustomThreshold c = parse_threshold_calibration(file, "t.toml");
  EXPECT_EQ(c.history().author, "test");
  ASSERT_EQ(c.points().size(), 3u);
  EXPECT_EQ(c.points()[0].log10_threshold_lx, -6.096910013008056);
  // The writer's numbers are the shortest exact ones: -3.1e-1 is written -0.31.
  std::string expected = file;
  expected.replace(expected.find("-3.1e-1"), 7, "-0.31");
  EXPECT_EQ(threshold_calibration_toml(c), expected);
  EXPECT_EQ(threshold_calibration_toml(parse_threshold_calibration(expected, "t2.toml")), expected);
}

TEST(ThresholdCalibration, ANonMonotoneEditIsRefusedAndTheCurveKept) {
  CustomThreshold c({{-2.0, -6.0}, {0.0, -5.5}, {2.0, -4.0}});
  const std::vector<ThresholdPoint> before = c.points();
  try {
    c.set_points({{-2.0, -6.0}, {2.5, -5.5}, {2.0, -4.0}});
    ADD_FAILURE() << "a point moved past its neighbour was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("control point 3 does not increase"), std::string::npos)
        << e.what();
  }
  ASSERT_EQ(c.points().size(), before.size());
  for (std::size_t i = 0; i < before.size(); ++i) {
    EXPECT_EQ(c.points()[i].log10_background_cd_m2, before[i].log10_background_cd_m2);
  }
}

TEST(TomlNumber, ShortestExactAndAlwaysAFloat) {
  EXPECT_EQ(toml_number(20000.0), "20000.0");
  EXPECT_EQ(toml_number(0.1), "0.1");
  EXPECT_EQ(toml_number(-5.2), "-5.2");
  EXPECT_EQ(toml_number(1e-30), "1e-30");
  EXPECT_THROW((void)toml_number(std::numeric_limits<double>::infinity()), std::invalid_argument);
}

}  // namespace
}  // namespace caligo
