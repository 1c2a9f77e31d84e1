#include "caligo/core/display_mapping.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace caligo {
namespace {

TEST(ThresholdKeepingMap, IdentityUpToTheKneeSoThresholdIsKept) {
  for (double ceiling : {2.0, 10.0, 1e3, 1e6}) {
    EXPECT_EQ(threshold_keeping_map(1.0, ceiling), 1.0) << ceiling;  // g(1) = 1
    EXPECT_EQ(threshold_keeping_map(0.3, ceiling), 0.3);
    EXPECT_EQ(threshold_keeping_map(0.0, ceiling), 0.0);
  }
  EXPECT_EQ(threshold_keeping_map(3.9, 1e3), 3.9);  // below the default knee of 4
}

TEST(ThresholdKeepingMap, CompressesSmoothlyAndMonotonicallyBelowTheCeiling) {
  for (double ceiling : {2.0, 8.0, 100.0, 1e5}) {
    double last = 0.0;
    for (double v = 0.0; v < 10.0 * ceiling; v += ceiling / 997.0) {
      const double g = threshold_keeping_map(v, ceiling);
      EXPECT_GE(g, last) << v;
      EXPECT_LE(g, ceiling) << v;
      last = g;
    }
    // C¹ at the knee: the slope just above it is 1.
    const double k = std::max(1.0, std::min(kDefaultVisibilityKnee, ceiling / 2.0));
    EXPECT_NEAR(
        (threshold_keeping_map(k + 1e-6, ceiling) - threshold_keeping_map(k, ceiling)) / 1e-6, 1.0,
        1e-5);
  }
}

TEST(ThresholdKeepingMap, ACeilingBelowThresholdClips) {
  EXPECT_EQ(threshold_keeping_map(5.0, 0.5), 0.5);
  EXPECT_EQ(threshold_keeping_map(0.2, 0.5), 0.2);
}

TEST(ThresholdKeepingMap, RefusesBadInput) {
  EXPECT_THROW((void)threshold_keeping_map(NAN, 10.0), std::invalid_argument);
  EXPECT_THROW((void)threshold_keeping_map(-1.0, 10.0), std::invalid_argument);
  EXPECT_THROW((void)threshold_keeping_map(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW((void)threshold_keeping_map(1.0, 10.0, 0.5), std::invalid_argument);
}

TEST(IlluminanceToneMap, IdentityBelowTheKneeAndMaximumOntoTheTop) {
  const IlluminanceToneMap t;
  EXPECT_EQ(t(Lux(0.01)).value(), 0.01);  // moonlight stays physically exact
  EXPECT_EQ(t(Lux(100.0)).value(), 100.0);
  EXPECT_NEAR(t(t.maximum).value(), t.display_top.value(), 1e-9);
  double last = 0.0;
  for (double e = 1e-4; e < 2e5; e *= 1.1) {
    EXPECT_GT(t(Lux(e)).value(), last);
    last = t(Lux(e)).value();
  }
  EXPECT_THROW((void)t(Lux(-1.0)), std::invalid_argument);
  IlluminanceToneMap bad;
  bad.display_top = Lux(50.0);  // below the knee
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace caligo
