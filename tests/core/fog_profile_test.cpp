// Fog with height: the closed-form optical depth against numerical integration along the line,
// the homogeneous limit, the instrument's height, and the slant visual range from the approach.
#include "caligo/core/fog_profile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "caligo/core/atmosphere.hpp"

namespace caligo {
namespace {

// ∫ σ(z(s)) ds along the line, composite Simpson on pieces split at the profile's kinks (the
// layer's top and, linear, the transition's end), where σ is smooth.
double numerical_depth(const FogProfile& f, double z1, double z2, double length) {
  std::vector<double> cuts{0.0, length};
  const double dz = z2 - z1;
  for (const double k : {f.top.value(), f.top.value() + f.transition_m.value()}) {
    if (dz != 0.0) {
      const double s = (k - z1) / dz * length;
      if (s > 0.0 && s < length) cuts.push_back(s);
    }
  }
  std::sort(cuts.begin(), cuts.end());
  double sum = 0.0;
  for (std::size_t p = 0; p + 1 < cuts.size(); ++p) {
    const double a = cuts[p], b = cuts[p + 1];
    const int n = 20000;
    const double h = (b - a) / n;
    const auto sigma = [&](double s) { return f.sigma_at(Metres(z1 + dz * s / length)).value(); };
    double acc = sigma(a) + sigma(b);
    for (int i = 1; i < n; ++i) acc += sigma(a + i * h) * (i % 2 == 1 ? 4.0 : 2.0);
    sum += acc * h / 3.0;
  }
  return sum;
}

FogProfile layer(FogTransition t) {
  FogProfile f;
  f.fog_sigma = PerMetre(0.0164), f.top = Metres(30.0), f.transition = t;
  f.transition_m = Metres(12.0), f.air_sigma = PerMetre(3e-4);
  f.validate();
  return f;
}

TEST(FogProfile, OpticalDepthIsTheNumericalIntegralAlongTheLine) {
  for (const FogTransition t : {FogTransition::linear, FogTransition::exponential}) {
    const FogProfile f = layer(t);
    SCOPED_TRACE(std::string(to_string(t)));
    // Lines from eyes below, inside and above the layer and its transition, at every slope.
    for (const double eye : {2.5, 20.0, 35.0, 41.0, 91.44, 300.0}) {
      for (const double deg : {0.5, 3.0, 10.0, 45.0}) {
        const double length = eye / std::sin(deg * kDeg);
        const double closed = f.optical_depth(Metres(eye), Metres(0.0), Metres(length));
        const double numeric = numerical_depth(f, eye, 0.0, length);
        EXPECT_NEAR(closed, numeric, 1e-6 * numeric) << "eye " << eye << " m, " << deg << " deg";
        // The same line the other way.
        EXPECT_NEAR(f.optical_depth(Metres(0.0), Metres(eye), Metres(length)), closed,
                    1e-12 * closed);
      }
    }
    // A level line: σ there times its length.
    EXPECT_DOUBLE_EQ(f.optical_depth(Metres(35.0), Metres(35.0), Metres(1000.0)),
                     f.sigma_at(Metres(35.0)).value() * 1000.0);
  }
}

TEST(FogProfile, AHomogeneousAtmosphereIsKoschmiedersAtEverySlope) {
  const FogProfile f = FogProfile::homogeneous(PerMetre(0.0164));
  for (const double deg : {0.0, 1.0, 3.0, 30.0}) {
    const SlantRange r = slant_visual_range(f, Metres(500.0), deg * kDeg);
    EXPECT_TRUE(r.reaches);
    EXPECT_NEAR(r.range.value(), -std::log(0.05) / 0.0164, 1e-6) << deg << " deg";
  }
  EXPECT_DOUBLE_EQ(f.column(Metres(42.0)), 0.0164 * 42.0);
}

TEST(FogProfile, FromTheApproachAShallowLayerShowsFartherThanTheRvr) {
  // A 30 m ground-fog layer, RVR 600 ft on the runway (Koschmieder: σ = −ln 0.05 / RVR), clear
  // air above (σ for 10 km): from 300 ft on a 3° approach the slant visual range exceeds the RVR.
  const double rvr = 600.0 * 0.3048;
  FogProfile shape = layer(FogTransition::exponential);
  shape.air_sigma = PerMetre(-std::log(0.05) / 10000.0);
  const FogProfile f = fog_for_instrument(shape, PerMetre(-std::log(0.05) / rvr));
  EXPECT_NEAR(f.fog_sigma.value(), -std::log(0.05) / rvr, 1e-15);
  const SlantRange r = slant_visual_range(f, Metres(300.0 * 0.3048), 3.0 * kDeg);
  EXPECT_TRUE(r.reaches);
  std::printf("RVR %.1f m on the runway; slant visual range from 300 ft on 3 deg: %.1f m\n", rvr,
              r.range.value());
  EXPECT_GT(r.range.value(), 2.0 * rvr);
  // Where it ends, the optical depth is −ln 0.05; the line from there on to the layer is in it.
  const double z_end = 300.0 * 0.3048 - r.range.value() * std::sin(3.0 * kDeg);
  EXPECT_NEAR(f.optical_depth(Metres(300.0 * 0.3048), Metres(z_end), r.range), -std::log(0.05),
              1e-7);
  // Down on the runway, level: the RVR itself.
  EXPECT_NEAR(slant_visual_range(f, Metres(2.5), 0.0).range.value(), rvr, 1e-6);
}

TEST(FogProfile, TheInstrumentAboveTheTopFixesSigmaInTheTransition) {
  FogProfile shape = layer(FogTransition::linear);
  shape.top = Metres(2.0);
  const FogProfile f = fog_for_instrument(shape, PerMetre(0.01));
  EXPECT_NEAR(f.sigma_at(Metres(2.5)).value(), 0.01, 1e-15);
  EXPECT_GT(f.fog_sigma.value(), 0.01);
  shape.top = Metres(0.5), shape.transition_m = Metres(1.0);  // clear air from 1.5 m
  EXPECT_THROW((void)fog_for_instrument(shape, PerMetre(0.01)), std::invalid_argument);
}

TEST(FogProfile, RefusesWhatIsNotAFog) {
  FogProfile f = layer(FogTransition::linear);
  f.air_sigma = PerMetre(0.1);  // clearer air cannot be thicker than the fog
  EXPECT_THROW(f.validate(), std::invalid_argument);
  f = layer(FogTransition::linear);
  f.top = Metres(0.0);
  EXPECT_THROW(f.validate(), std::invalid_argument);
  EXPECT_THROW((void)slant_visual_range(layer(FogTransition::linear), Metres(10.0), 2.0),
               std::invalid_argument);  // 2 rad is past straight down
}

}  // namespace
}  // namespace caligo
