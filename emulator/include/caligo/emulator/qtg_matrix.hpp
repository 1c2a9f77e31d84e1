// Large test matrices for `caligo qtg` (docs/qtg.md, "Test matrices"): airports × RVR or
// visibility × time of day × displays × wheel heights × visibility modes, as a TOML file whose
// axes multiply out into numbered cases, and the shards a job array runs them in.
//
// Cases are numbered in the axes' fixed order (scene slowest, then display, setting, lighting,
// height, visibility mode fastest); shard I of N (1-based) runs the cases whose number k has
// k mod N = I − 1, so every shard gets a like mix. The matrix's fingerprint (FNV-1a 64 of its
// canonical form) ties the shards' lines to the matrix they came from.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace caligo::emulator {

class QtgMatrixError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct QtgCase {
  std::size_t index = 0;
  std::string scene, display;            // as the matrix gives them
  std::string scene_file, display_file;  // to open: relative to the matrix file's folder
  std::string setting;  // vgs: the RVR; features: the visibility (lengths with their units)
  std::string background, time;  // one of them set (the lighting axis)
  std::string height;            // vgs: the main-wheel height
  std::string visibility_mode;   // "rvr" or "flight"
};

struct QtgMatrix {
  std::string test;  // "vgs" or "features"
  std::vector<std::string> scenes{"default"}, displays{"default"}, settings;
  std::vector<std::string> backgrounds, times;  // at most one of the two non-empty
  std::vector<std::string> heights{"100ft"}, visibility_modes{"rvr"};
  std::uint64_t fingerprint = 0;
  std::string folder;  // of the file it was loaded from (relative scene and display files)

  [[nodiscard]] std::size_t size() const;
  [[nodiscard]] QtgCase at(std::size_t index) const;  // std::out_of_range past size()
};

// matrix.toml; QtgMatrixError with "file:line: key ..." for a bad one (every value is checked
// as its option would check it: lengths, luminances, times, modes).
QtgMatrix parse_qtg_matrix(std::string_view text, const std::string& source);
// Loaded from a file, scene and display files are opened relative to the file's folder.
QtgMatrix load_qtg_matrix(const std::string& path);

struct Shard {
  std::size_t index = 1, count = 1;  // 1 <= index <= count
};
// "I/N"; std::invalid_argument naming the problem.
Shard parse_shard(std::string_view text);
// The case numbers shard `s` runs of a matrix of `cases`.
std::vector<std::size_t> shard_cases(std::size_t cases, Shard s);

}  // namespace caligo::emulator
