#include "caligo/protocol/intensity_code.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace caligo::protocol {
namespace {

// The claims of the code, over every one of its 65536 values.
TEST(IntensityEncoding, RangeStepMonotoneAndRoundTripOverEveryCode) {
  const IntensityEncoding enc(2e-7);
  double max_step = 0.0;
  for (int c = 0; c <= kMaxCode; ++c) {
    const auto code = static_cast<std::uint16_t>(c);
    const double e = enc.energy(code);
    ASSERT_TRUE(std::isfinite(e) && e > 0.0);
    ASSERT_EQ(enc.encode(e), code) << "round trip of code " << c;
    if (c > 0) {
      const double prev = enc.energy(static_cast<std::uint16_t>(c - 1));
      ASSERT_GT(e, prev) << "monotone at " << c;
      max_step = std::max(max_step, (e - prev) / prev);
    }
  }
  EXPECT_LE(max_step, 1.0 / 2048.0 + 1e-15);                 // at most 0.05 %, far inside 1 %
  EXPECT_GE(std::log10(enc.max_energy() / enc.lsb()), 9.6);  // at least 5 decades
  EXPECT_EQ(enc.energy(0), 2e-7);
}

TEST(IntensityEncoding, NearestCodeAndClamps) {
  const IntensityEncoding enc(1.0);
  for (double e = 1.0; e < 1e9; e *= 1.37) {
    const std::uint16_t c = enc.encode(e);
    EXPECT_LE(std::fabs(enc.energy(c) / e - 1.0), 0.5 / 2048.0 + 1e-12) << e;
  }
  EXPECT_EQ(enc.encode(0.0), 0);
  EXPECT_EQ(enc.encode(-5.0), 0);
  EXPECT_EQ(enc.encode(std::numeric_limits<double>::quiet_NaN()), 0);
  EXPECT_EQ(enc.encode(1e300), kMaxCode);
  EXPECT_EQ(enc.encode(std::numeric_limits<double>::infinity()), kMaxCode);
  EXPECT_THROW(IntensityEncoding(0.0), std::invalid_argument);
  EXPECT_THROW(IntensityEncoding(NAN), std::invalid_argument);
}

}  // namespace
}  // namespace caligo::protocol
