// A test matrix either loads — and then every case it numbers can be drawn, each of its axis
// values one the matrix holds, and every shard split covers each case exactly once — or is
// refused with QtgMatrixError; nothing else may happen. The shard parser takes the input too.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "caligo/emulator/qtg_matrix.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const caligo::emulator::QtgMatrix m = caligo::emulator::parse_qtg_matrix(text, "fuzz.toml");
    const std::size_t n = m.size();
    if (n == 0) std::abort();
    for (const std::size_t k : {std::size_t{0}, n / 2, n - 1}) {
      const caligo::emulator::QtgCase c = m.at(k);
      if (c.index != k || c.setting.empty() || (c.background.empty() == c.time.empty())) {
        std::abort();
      }
    }
    try {
      (void)m.at(n);
      std::abort();
    } catch (const std::out_of_range&) {
    }
    if (n <= 10000) {
      std::vector<int> seen(n, 0);
      for (std::size_t i = 1; i <= 3; ++i) {
        for (const std::size_t k : caligo::emulator::shard_cases(n, {i, 3})) ++seen[k];
      }
      for (const int s : seen) {
        if (s != 1) std::abort();
      }
    }
  } catch (const caligo::emulator::QtgMatrixError&) {
  }
  try {
    const caligo::emulator::Shard s = caligo::emulator::parse_shard(text);
    if (s.index < 1 || s.index > s.count) std::abort();
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
