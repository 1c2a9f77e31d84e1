#include "caligo/calligraphic/encoding.hpp"

#include <cmath>
#include <stdexcept>

namespace caligo::calligraphic {

IntensityEncoding::IntensityEncoding(double lsb) : lsb_(lsb) {
  if (!std::isfinite(lsb) || !(lsb > 0.0)) {
    throw std::invalid_argument("intensity encoding: the smallest energy must be finite and > 0");
  }
}

double IntensityEncoding::energy(std::uint16_t code) const {
  const int e = code >> kMantissaBits;
  const int m = code & ((1 << kMantissaBits) - 1);
  return std::ldexp(lsb_ * (1.0 + m / 2048.0), e);
}

std::uint16_t IntensityEncoding::encode(double e) const {
  if (!(e > lsb_)) return 0;  // also NaN
  const double x = e / lsb_;  // > 1
  if (!std::isfinite(x)) return kMaxCode;
  int exp = 0;
  const double f = std::frexp(x, &exp);  // x = f 2^exp, f in [0.5, 1)
  int ex = exp - 1;                      // x = (2 f) 2^ex, 2 f in [1, 2)
  if (ex >= (1 << kExponentBits)) return kMaxCode;
  // The nearest mantissa step (ties away from zero).
  long m = std::lround((2.0 * f - 1.0) * 2048.0);
  if (m == 2048) m = 0, ++ex;  // rounded up to the next power of two
  if (ex >= (1 << kExponentBits)) return kMaxCode;
  return static_cast<std::uint16_t>((ex << kMantissaBits) | m);
}

}  // namespace caligo::calligraphic
