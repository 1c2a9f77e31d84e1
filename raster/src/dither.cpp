#include "caligo/raster/dither.hpp"

#include <immintrin.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

namespace caligo::raster {
namespace {

constexpr int kN = kBlueNoiseSize;
constexpr int kCells = kN * kN;
constexpr int kTile = 16;  // the void-and-cluster tile
constexpr int kTileCells = kTile * kTile;

// Void-and-cluster (Ulichney, "The void-and-cluster method for dither array generation", 1993)
// on a 16 × 16 torus: a Gaussian (σ = 1.5 pixels) energy; the tightest cluster is the set cell
// with the most energy, the largest void the empty cell with the least.
struct Energy {
  std::vector<float> kernel = std::vector<float>(kTileCells);
  std::vector<float> e = std::vector<float>(kTileCells, 0.0f);
  Energy() {
    for (int dy = 0; dy < kTile; ++dy) {
      for (int dx = 0; dx < kTile; ++dx) {
        const int wx = std::min(dx, kTile - dx), wy = std::min(dy, kTile - dy);
        kernel[dy * kTile + dx] =
            std::exp(-static_cast<float>(wx * wx + wy * wy) / (2.0f * 1.5f * 1.5f));
      }
    }
  }
  void add(int cell, float sign) {
    const int cx = cell % kTile, cy = cell / kTile;
    for (int y = 0; y < kTile; ++y) {
      const int dy = (y - cy + kTile) % kTile;
      for (int x = 0; x < kTile; ++x) {
        e[y * kTile + x] += sign * kernel[dy * kTile + (x - cx + kTile) % kTile];
      }
    }
  }
  // Among cells in `state`, the one with the most (tightest cluster) or least (largest void)
  // energy; ties to the lowest index, for determinism.
  [[nodiscard]] int extreme(const std::vector<std::uint8_t>& bits, std::uint8_t state,
                            bool most) const {
    int best = -1;
    for (int i = 0; i < kTileCells; ++i) {
      if (bits[i] != state) continue;
      if (best < 0 || (most ? e[i] > e[best] : e[i] < e[best])) best = i;
    }
    return best;
  }
};

// Ranks 0..255 of the 16 × 16 blue-noise tile.
std::vector<int> void_and_cluster_tile() {
  // Initial pattern: a tenth of the cells, picked by a fixed linear congruential sequence, then
  // moved from tightest cluster to largest void until that changes nothing.
  std::vector<std::uint8_t> bits(kTileCells, 0);
  Energy en;
  std::uint64_t state = 0x2545F4914F6CDD1Dull;
  const int ones = kTileCells / 10;
  for (int placed = 0; placed < ones;) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    const int cell = static_cast<int>((state >> 33) % kTileCells);
    if (bits[cell] == 0) bits[cell] = 1, en.add(cell, 1.0f), ++placed;
  }
  for (int guard = 0; guard < 10 * kTileCells; ++guard) {
    const int cluster = en.extreme(bits, 1, true);
    bits[cluster] = 0, en.add(cluster, -1.0f);
    const int vacancy = en.extreme(bits, 0, false);
    bits[vacancy] = 1, en.add(vacancy, 1.0f);
    if (vacancy == cluster) break;
  }
  std::vector<int> rank(kTileCells, -1);
  {  // Phase 1: rank the initial ones, removing the tightest cluster each time.
    std::vector<std::uint8_t> b = bits;
    Energy e1 = en;
    for (int r = ones - 1; r >= 0; --r) {
      const int cluster = e1.extreme(b, 1, true);
      b[cluster] = 0, e1.add(cluster, -1.0f);
      rank[cluster] = r;
    }
  }
  for (int r = ones; r < kTileCells; ++r) {  // Phases 2 and 3: fill the largest voids in turn.
    const int vacancy = en.extreme(bits, 0, false);
    bits[vacancy] = 1, en.add(vacancy, 1.0f);
    rank[vacancy] = r;
  }
  return rank;
}

// The 64 × 64 mask: the 16 × 16 tile's rank, refined by a 4 × 4 ordered (Bayer) offset across
// the tiles so that all 4096 values differ. Every 16 × 16 window then holds each of the tile's 256
// levels once, so a patch's mean is exact to 1/256 of the step between two codes.
std::array<float, kCells> make_mask() {
  static constexpr int kBayer4[4][4] = {
      {0, 8, 2, 10}, {12, 4, 14, 6}, {3, 11, 1, 9}, {15, 7, 13, 5}};
  const std::vector<int> tile = void_and_cluster_tile();
  std::array<float, kCells> mask{};
  for (int y = 0; y < kN; ++y) {
    for (int x = 0; x < kN; ++x) {
      const int level = tile[(y % kTile) * kTile + x % kTile];
      const int fine = kBayer4[(y / kTile) % 4][(x / kTile) % 4];
      mask[y * kN + x] = (static_cast<float>(level * 16 + fine) + 0.5f) / kCells;
    }
  }
  return mask;
}

}  // namespace

const std::array<float, kCells>& blue_noise_mask() {
  static const std::array<float, kCells> mask = make_mask();
  return mask;
}

float dither_threshold(int x, int y, std::uint64_t frame) {
  const std::array<float, kCells>& m = blue_noise_mask();
  const int cell = (y & (kN - 1)) * kN + (x & (kN - 1));
  // Golden-ratio steps in time: any run of frames spreads each pixel's thresholds evenly.
  const double t =
      static_cast<double>(m[cell]) + static_cast<double>(frame % 1000003ull) * 0.6180339887498949;
  return static_cast<float>(t - std::floor(t));
}

namespace {

// Bucket keys of the code search: a positive float's bits above this many (exponent and the top
// nine mantissa bits).
constexpr int kShiftBits = 14;

struct RowTables {
  const float* light;  // L(c), c = 0..255
  const float* next;   // L(c + 1), +∞ for c = 255
  const float* step;   // L(c + 1) - L(c), 0 for c = 255
  const std::int32_t* start;
  std::uint32_t key0;
  float bottom, top;
};

// One pixel: the code just below l (from `lo`, at most `steps` codes up), then up one with
// probability p = (l - L(lo)) / (L(hi) - L(lo)) against the threshold — threshold < p, without
// dividing; never at the top code (its step is 0) or at black (l - L(0) = 0). NaN and negative
// light show as black, above-peak as the top code; `counted` is set for both.
inline std::uint8_t dither_pixel(float raw, float threshold, const RowTables& t, int& counted) {
  counted = !(raw >= 0.0f) || raw > t.top;
  const float l = raw > t.bottom ? (raw < t.top ? raw : t.top) : t.bottom;
  int lo = t.start[(std::bit_cast<std::uint32_t>(l) >> kShiftBits) - t.key0];
  while (t.next[lo] <= l) ++lo;
  const bool up = threshold * t.step[lo] < l - t.light[lo];
  return static_cast<std::uint8_t>(lo + (up ? 1 : 0));
}

// What a bucket of the code search holds, packed so that a pixel needs two 64-bit loads: the code
// at or below the bucket's smallest float, the light of it and of the next two codes (the code
// above the top code lights as the top code: its step is 0).
struct alignas(16) Bucket {
  float l0, l1, l2;
  std::int32_t lo;
};

// One pixel of a row where one step from the bucket's code always reaches the code: the code
// just below l is lo or lo + 1, the step to the next code the difference of their lights (the
// same single-precision subtraction as the code tables'), then up one against the threshold.
inline std::uint8_t dither_packed_pixel(float raw, float threshold, const Bucket* buckets,
                                        std::uint32_t key0, float bottom, float top,
                                        std::uint32_t& count) {
  count += (!(raw >= 0.0f) || raw > top) ? 1u : 0u;
  const float l = raw > bottom ? (raw < top ? raw : top) : bottom;
  const Bucket& b = buckets[(std::bit_cast<std::uint32_t>(l) >> kShiftBits) - key0];
  const bool next = b.l1 <= l;
  const float below = next ? b.l1 : b.l0, above = next ? b.l2 : b.l1;
  const bool up = threshold * (above - below) < l - below;
  return static_cast<std::uint8_t>(b.lo + (next ? 1 : 0) + (up ? 1 : 0));
}

std::size_t dither_row_packed(const float* in, std::uint8_t* out, int width, const float* threshold,
                              const Bucket* buckets, std::uint32_t key0, float bottom, float top) {
  std::uint32_t count = 0;
  for (int x = 0; x < width; ++x) {
    out[x] = dither_packed_pixel(in[x], threshold[x & (kN - 1)], buckets, key0, bottom, top, count);
  }
  return count;
}

// The same, eight pixels at a time with AVX2: two 64-bit gathers a pixel (the bucket's first
// and second halves), the same IEEE single-precision operations in the same order, so the bytes
// are those of the scalar row.
[[gnu::target("avx2")]] std::size_t dither_row_packed_avx2(const float* in, std::uint8_t* out,
                                                           int width, const float* threshold,
                                                           const Bucket* buckets,
                                                           std::uint32_t key0, float bottom,
                                                           float top) {
  const __m256 vbottom = _mm256_set1_ps(bottom), vtop = _mm256_set1_ps(top);
  const __m256 zero = _mm256_setzero_ps();
  const __m256i vkey0 = _mm256_set1_epi32(static_cast<int>(key0));
  const auto* base = reinterpret_cast<const long long*>(buckets);
  std::uint32_t count = 0;
  int x = 0;
  for (; x + 8 <= width; x += 8) {
    const __m256 raw = _mm256_loadu_ps(in + x);
    // Out of range: not >= 0 (NaN, negative) or above the top.
    const __m256 bad =
        _mm256_or_ps(_mm256_cmp_ps(raw, zero, _CMP_NGE_UQ), _mm256_cmp_ps(raw, vtop, _CMP_GT_OQ));
    count += static_cast<std::uint32_t>(__builtin_popcount(_mm256_movemask_ps(bad)));
    // l = raw > bottom ? min(raw, top) : bottom (NaN is not > bottom).
    const __m256 l = _mm256_blendv_ps(vbottom, _mm256_min_ps(raw, vtop),
                                      _mm256_cmp_ps(raw, vbottom, _CMP_GT_OQ));
    const __m256i key =
        _mm256_sub_epi32(_mm256_srli_epi32(_mm256_castps_si256(l), kShiftBits), vkey0);
    // Bucket index × 2 in 64-bit units: (l0, l1) at 2k, (l2, lo) at 2k + 1.
    const __m256i k2 = _mm256_slli_epi32(key, 1);
    const __m128i k2lo = _mm256_castsi256_si128(k2), k2hi = _mm256_extracti128_si256(k2, 1);
    const __m256i a0 = _mm256_i32gather_epi64(base, k2lo, 8);
    const __m256i a1 = _mm256_i32gather_epi64(base, k2hi, 8);
    const __m256i b0 = _mm256_i32gather_epi64(base + 1, k2lo, 8);
    const __m256i b1 = _mm256_i32gather_epi64(base + 1, k2hi, 8);
    // Even floats of the pairs, then odd; shuffle_ps works per 128-bit lane, so the pixels come
    // out as 0 1 4 5 | 2 3 6 7 and a 64-bit permute puts them in order.
#define CALIGO_PAIRS(P, Q, IMM)                                                                 \
  _mm256_castpd_ps(_mm256_permute4x64_pd(                                                       \
      _mm256_castps_pd(_mm256_shuffle_ps(_mm256_castsi256_ps(P), _mm256_castsi256_ps(Q), IMM)), \
      0xD8))
    const __m256 l0 = CALIGO_PAIRS(a0, a1, 0x88), l1 = CALIGO_PAIRS(a0, a1, 0xDD);
    const __m256 l2 = CALIGO_PAIRS(b0, b1, 0x88);
    const __m256i lo = _mm256_castps_si256(CALIGO_PAIRS(b0, b1, 0xDD));
#undef CALIGO_PAIRS
    const __m256 next = _mm256_cmp_ps(l1, l, _CMP_LE_OQ);
    const __m256 below = _mm256_blendv_ps(l0, l1, next);
    const __m256 above = _mm256_blendv_ps(l1, l2, next);
    const __m256 t = _mm256_loadu_ps(threshold + (x & (kN - 1)));
    const __m256 up = _mm256_cmp_ps(_mm256_mul_ps(t, _mm256_sub_ps(above, below)),
                                    _mm256_sub_ps(l, below), _CMP_LT_OQ);
    // code = lo + next + up (each mask is -1 where set).
    const __m256i code =
        _mm256_sub_epi32(_mm256_sub_epi32(lo, _mm256_castps_si256(next)), _mm256_castps_si256(up));
    const __m128i c16 =
        _mm_packus_epi32(_mm256_castsi256_si128(code), _mm256_extracti128_si256(code, 1));
    const __m128i c8 = _mm_packus_epi16(c16, c16);
    _mm_storel_epi64(reinterpret_cast<__m128i*>(out + x), c8);
  }
  for (; x < width; ++x) {
    out[x] = dither_packed_pixel(in[x], threshold[x & (kN - 1)], buckets, key0, bottom, top, count);
  }
  return count;
}

// The window rows (AVX-512): a block of 16 pixels is searched within the 8 codes from just below
// the lower of its first and last pixels' codes (from the bucket table, no search), so that a
// pixel's code takes three in-register permutes instead of two gathers. A block with a pixel
// outside the window (an edge, noise), out of range or not a number goes to the other rows, a
// pair of blocks at a time; both find the same code (the largest with L(c) <= l) and make the
// same decision in the same operations, so the bytes do not depend on the path.
struct WindowTables {
  const float* light;  // L(c), c = 0..255, then +∞ (a window reads 16 from any base <= 248)
  const float* next;   // L(c + 1), L(255) at 255 (its step is 0), then +∞
  const float* step;   // L(c + 1) - L(c) as the other rows subtract it, 0 from 255 on
  const std::int32_t* start;
  std::uint32_t key0, keys;
};
constexpr int kWindowCodes = 8;
constexpr int kWindowPadding = 16;

// The window's first code for the block at p: three below the bucket code of its middle pixel,
// whose code is that or the next, so the window reaches three codes either side of it; one
// lookup a block (any float: a key out of the table reads its last bucket, and the block then
// fails the check).
template <int kMiddle>
inline int window_base(const float* p, const WindowTables& w) {
  const std::uint32_t key = (std::bit_cast<std::uint32_t>(p[kMiddle]) >> kShiftBits) - w.key0;
  return std::clamp(w.start[std::min(key, w.keys - 1)] - 3, 0, 256 - kWindowCodes);
}

// The rows of the portable and AVX2 kernels, chosen once a frame: the generic search where a
// step from the bucket's code may not reach the code, else the packed buckets, scalar or AVX2.
// The window rows hand them the blocks they cannot take (spans of at most 32 pixels from a
// multiple of 32); they also take whole rows.
struct OtherRows {
  enum class Kind { generic, packed, packed_avx2 } kind;
  const RowTables* tables;
  const Bucket* buckets;
  std::uint32_t key0;
  float bottom, top;
  std::size_t row(const float* in, std::uint8_t* out, int n, const float* threshold) const;
};

// One block: the code by binary search in the window (L(base + 4), then the permuted L at
// i + 2 and i + 1), then up one against the threshold as in the other rows (the step to the next
// code from its table: the same single-precision difference, found once).
#define CALIGO_WINDOW_BLOCK(L, BASE, THRESHOLD, OUT)                                              \
  do {                                                                                            \
    const __m512 wl = _mm512_loadu_ps(w.light + (BASE)), ws = _mm512_loadu_ps(w.step + (BASE));   \
    __m512i i = _mm512_maskz_mov_epi32(                                                           \
        _mm512_cmp_ps_mask(L, _mm512_set1_ps(w.light[(BASE) + 4]), _CMP_GE_OQ), four);            \
    const __m512i i2 = _mm512_add_epi32(i, two);                                                  \
    i = _mm512_mask_blend_epi32(_mm512_cmp_ps_mask(L, _mm512_permutexvar_ps(i2, wl), _CMP_GE_OQ), \
                                i, i2);                                                           \
    const __m512i i1 = _mm512_add_epi32(i, one);                                                  \
    i = _mm512_mask_blend_epi32(_mm512_cmp_ps_mask(L, _mm512_permutexvar_ps(i1, wl), _CMP_GE_OQ), \
                                i, i1);                                                           \
    const __m512 below = _mm512_permutexvar_ps(i, wl);                                            \
    const __mmask16 up = _mm512_cmp_ps_mask(                                                      \
        _mm512_mul_ps(_mm512_loadu_ps(THRESHOLD), _mm512_permutexvar_ps(i, ws)),                  \
        _mm512_sub_ps(L, below), _CMP_LT_OQ);                                                     \
    const __m512i code = _mm512_add_epi32(i, _mm512_set1_epi32(BASE));                            \
    OUT = _mm512_cvtepi32_epi8(_mm512_mask_add_epi32(code, up, code, one));                       \
  } while (false)

// GCC 12's AVX-512 headers trip its own -Wmaybe-uninitialized (GCC bug 105593: the intrinsics'
// deliberately undefined "pass-through" operands).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
[[gnu::target("avx512f")]] std::size_t dither_row_window_avx512(const float* in, std::uint8_t* out,
                                                                int width, const float* threshold,
                                                                const WindowTables& w,
                                                                const OtherRows& fallback,
                                                                int& pairs_handed_on) {
  const __m512i four = _mm512_set1_epi32(4), two = _mm512_set1_epi32(2), one = _mm512_set1_epi32(1);
  const int pairs = width / 32;
  std::size_t count = 0;
  for (int p = 0; p < pairs; ++p) {
    const int x = 32 * p;
    const __m512 l0 = _mm512_loadu_ps(in + x), l1 = _mm512_loadu_ps(in + x + 16);
    const int b0 = window_base<8>(in + x, w), b1 = window_base<8>(in + x + 16, w);
    // Inside the window: L(base) <= l < L(base + 8); so also not NaN, >= 0 and below the top.
    const __mmask16 inside =
        _mm512_cmp_ps_mask(l0, _mm512_set1_ps(w.light[b0]), _CMP_GE_OQ) &
        _mm512_cmp_ps_mask(l0, _mm512_set1_ps(w.next[b0 + kWindowCodes - 1]), _CMP_LT_OQ) &
        _mm512_cmp_ps_mask(l1, _mm512_set1_ps(w.light[b1]), _CMP_GE_OQ) &
        _mm512_cmp_ps_mask(l1, _mm512_set1_ps(w.next[b1 + kWindowCodes - 1]), _CMP_LT_OQ);
    const float* t = threshold + (x & (kN - 1));
    if (inside != 0xFFFF) {
      count += fallback.row(in + x, out + x, 32, t);
      ++pairs_handed_on;
      continue;
    }
    __m128i c0, c1;
    CALIGO_WINDOW_BLOCK(l0, b0, t, c0);
    CALIGO_WINDOW_BLOCK(l1, b1, t + 16, c1);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + x), c0);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + x + 16), c1);
  }
  const int x = 32 * pairs;
  if (x < width) count += fallback.row(in + x, out + x, width - x, threshold + (x & (kN - 1)));
  return count;
}
#undef CALIGO_WINDOW_BLOCK
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

// The window rows with AVX2: blocks of 8 pixels, the window's 8 codes one register, so the
// permutes of the AVX-512 rows are AVX2's 8-lane ones; the same search, decision and hand-on.
// One block into `OUT` (the codes as 32-bit lanes).
#define CALIGO_WINDOW_BLOCK8(L, BASE, THRESHOLD, OUT)                                              \
  do {                                                                                             \
    const __m256 wl = _mm256_loadu_ps(w.light + (BASE)), ws = _mm256_loadu_ps(w.step + (BASE));    \
    __m256i i = _mm256_and_si256(                                                                  \
        _mm256_castps_si256(_mm256_cmp_ps(L, _mm256_set1_ps(w.light[(BASE) + 4]), _CMP_GE_OQ)),    \
        four);                                                                                     \
    const __m256i i2 = _mm256_add_epi32(i, two);                                                   \
    i = _mm256_blendv_epi8(                                                                        \
        i, i2,                                                                                     \
        _mm256_castps_si256(_mm256_cmp_ps(L, _mm256_permutevar8x32_ps(wl, i2), _CMP_GE_OQ)));      \
    const __m256i i1 = _mm256_add_epi32(i, one);                                                   \
    i = _mm256_blendv_epi8(                                                                        \
        i, i1,                                                                                     \
        _mm256_castps_si256(_mm256_cmp_ps(L, _mm256_permutevar8x32_ps(wl, i1), _CMP_GE_OQ)));      \
    const __m256 below = _mm256_permutevar8x32_ps(wl, i);                                          \
    const __m256 up =                                                                              \
        _mm256_cmp_ps(_mm256_mul_ps(_mm256_loadu_ps(THRESHOLD), _mm256_permutevar8x32_ps(ws, i)),  \
                      _mm256_sub_ps(L, below), _CMP_LT_OQ);                                        \
    /* base + i, and one more where up (the mask is -1 there) */                                   \
    OUT = _mm256_sub_epi32(_mm256_add_epi32(i, _mm256_set1_epi32(BASE)), _mm256_castps_si256(up)); \
  } while (false)

[[gnu::target("avx2")]] std::size_t dither_row_window_avx2(const float* in, std::uint8_t* out,
                                                           int width, const float* threshold,
                                                           const WindowTables& w,
                                                           const OtherRows& fallback,
                                                           int& pairs_handed_on) {
  const __m256i four = _mm256_set1_epi32(4), two = _mm256_set1_epi32(2), one = _mm256_set1_epi32(1);
  // The two blocks' codes, packed to 16-bit and 8-bit lanes per 128-bit half, put in order.
  const __m256i order = _mm256_setr_epi32(0, 4, 1, 5, 2, 6, 3, 7);
  const int pairs = width / 16;
  std::size_t count = 0;
  for (int p = 0; p < pairs; ++p) {
    const int x = 16 * p;
    const __m256 l0 = _mm256_loadu_ps(in + x), l1 = _mm256_loadu_ps(in + x + 8);
    const int b0 = window_base<4>(in + x, w), b1 = window_base<4>(in + x + 8, w);
    // Inside the window: L(base) <= l < L(base + 8); so also not NaN, >= 0 and below the top.
    const __m256 inside = _mm256_and_ps(
        _mm256_and_ps(_mm256_cmp_ps(l0, _mm256_set1_ps(w.light[b0]), _CMP_GE_OQ),
                      _mm256_cmp_ps(l0, _mm256_set1_ps(w.next[b0 + kWindowCodes - 1]), _CMP_LT_OQ)),
        _mm256_and_ps(
            _mm256_cmp_ps(l1, _mm256_set1_ps(w.light[b1]), _CMP_GE_OQ),
            _mm256_cmp_ps(l1, _mm256_set1_ps(w.next[b1 + kWindowCodes - 1]), _CMP_LT_OQ)));
    const float* t = threshold + (x & (kN - 1));
    if (_mm256_movemask_ps(inside) != 0xFF) {
      count += fallback.row(in + x, out + x, 16, t);
      ++pairs_handed_on;
      continue;
    }
    __m256i c0, c1;
    CALIGO_WINDOW_BLOCK8(l0, b0, t, c0);
    CALIGO_WINDOW_BLOCK8(l1, b1, t + 8, c1);
    // Per half: c0 then c1, 4 codes each, as 16 bits then 8; the dwords 0 4 1 5 hold them in order.
    const __m256i w16 = _mm256_packus_epi32(c0, c1);
    const __m256i bytes = _mm256_permutevar8x32_epi32(_mm256_packus_epi16(w16, w16), order);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + x), _mm256_castsi256_si128(bytes));
  }
  const int x = 16 * pairs;
  if (x < width) count += fallback.row(in + x, out + x, width - x, threshold + (x & (kN - 1)));
  return count;
}
#undef CALIGO_WINDOW_BLOCK8

std::size_t dither_row(const float* in, std::uint8_t* out, int width, const float* threshold,
                       const RowTables& t) {
  std::size_t count = 0;
  for (int x = 0; x < width; ++x) {
    int counted = 0;
    out[x] = dither_pixel(in[x], threshold[x & (kN - 1)], t, counted);
    count += static_cast<std::size_t>(counted);
  }
  return count;
}

std::size_t OtherRows::row(const float* in, std::uint8_t* out, int n,
                           const float* threshold) const {
  switch (kind) {
    case Kind::generic:
      return dither_row(in, out, n, threshold, *tables);
    case Kind::packed:
      return dither_row_packed(in, out, n, threshold, buckets, key0, bottom, top);
    case Kind::packed_avx2:
      return dither_row_packed_avx2(in, out, n, threshold, buckets, key0, bottom, top);
  }
  return 0;
}

}  // namespace

bool dither_kernel_available(DitherKernel kernel) {
  switch (kernel) {
    case DitherKernel::automatic:
    case DitherKernel::portable:
      return true;
    case DitherKernel::avx2:
      return __builtin_cpu_supports("avx2");
    case DitherKernel::avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx2");
  }
  return false;
}

std::size_t dither_to_8bit(std::span<const float> luminance, int width, int height,
                           const Eotf& eotf, std::uint64_t frame, std::span<std::uint8_t> out) {
  return dither_to_8bit(luminance, width, height, eotf, frame, out, DitherKernel::automatic);
}

namespace {

DitherKernel resolve_kernel(DitherKernel kernel) {
  if (kernel == DitherKernel::automatic) {
    static const DitherKernel best =
        dither_kernel_available(DitherKernel::avx512) ? DitherKernel::avx512
        : dither_kernel_available(DitherKernel::avx2) ? DitherKernel::avx2
                                                      : DitherKernel::portable;
    return best;
  }
  if (!dither_kernel_available(kernel)) {
    throw std::invalid_argument("dither: this CPU lacks the instructions of the kernel asked for");
  }
  return kernel;
}

}  // namespace

// Everything a row needs for one EOTF and one frame, made once.
struct RowDitherer::Tables {
  // The light of every code, once, and the step to the next (0 above the top code); padded for
  // the window rows, which read 16 codes from any base up to 248.
  std::array<float, 256 + kWindowPadding> code_light{}, code_next{}, window_next{};
  std::array<float, 256 + kWindowPadding> code_step{};
  std::vector<std::int32_t> start;
  std::array<float, kCells> threshold{};
  std::vector<Bucket> buckets;
  RowTables tables{};
  OtherRows rows{};
  WindowTables window{};
  DitherKernel kernel = DitherKernel::portable;
  std::array<bool, 3> windows_pay{true, true, true};  // by stream
};

RowDitherer::RowDitherer(const Eotf& eotf, std::uint64_t frame, int width, DitherKernel kernel)
    : t_(std::make_unique<Tables>()), width_(width) {
  if (width <= 0) throw std::invalid_argument("dither: width must be > 0");
  Tables& t = *t_;
  t.kernel = resolve_kernel(kernel);
  auto& code_light = t.code_light;
  auto& code_next = t.code_next;
  for (int c = 0; c < 256; ++c) {
    code_light[c] = static_cast<float>(eotf.luminance(c / 255.0).value());
  }
  for (int c = 0; c < 255; ++c) t.code_step[c] = code_light[c + 1] - code_light[c];
  // The light of the next code up, +∞ above the top: "has l reached the next code" never passes
  // the top.
  for (int c = 0; c < 255; ++c) code_next[c] = code_light[c + 1];
  code_next[255] = std::numeric_limits<float>::infinity();
  for (int c = 256; c < 256 + kWindowPadding; ++c) {
    code_light[c] = code_next[c] = std::numeric_limits<float>::infinity();
  }
  // The window rows' next light: the top code's own at the top (a step of 0; a pixel at the top
  // itself is outside every window and goes to the other rows).
  t.window_next = code_next;
  t.window_next[255] = code_light[255];
  const float bottom = code_light[0], top = code_light[255];
  // Where a luminance's code is: the code at or below the smallest float of each bucket of the
  // float's exponent and top nine mantissa bits (buckets 0.2 % wide; positive floats order like
  // their bits). A gamma display's codes are at least 0.5 % apart, so one step from there
  // reaches the code; `one_step` checks it for this EOTF (a measured table may crowd codes).
  constexpr int kShift = kShiftBits;
  const std::uint32_t key0 = std::bit_cast<std::uint32_t>(bottom) >> kShift;
  const std::uint32_t key1 = std::bit_cast<std::uint32_t>(top) >> kShift;
  t.start.resize(key1 - key0 + 1);
  bool one_step = true;
  for (std::uint32_t key = key0, lo = 0; key <= key1; ++key) {
    const float smallest = std::bit_cast<float>(key << kShift);
    while (lo < 254 && code_light[lo + 1] <= smallest) ++lo;
    t.start[key - key0] = static_cast<std::int32_t>(lo);
    const float largest = std::bit_cast<float>(((key + 1) << kShift) - 1);
    if (lo + 2 <= 255 && code_light[lo + 2] <= largest) one_step = false;
  }
  // This frame's thresholds, once.
  for (int c = 0; c < kCells; ++c) t.threshold[c] = dither_threshold(c % kN, c / kN, frame);
  t.tables = {
      code_light.data(), code_next.data(), t.code_step.data(), t.start.data(), key0, bottom, top};
  // The buckets packed for the one-step rows: the code and the light of it and the next two.
  if (one_step) {
    t.buckets.resize(t.start.size());
    for (std::size_t k = 0; k < t.start.size(); ++k) {
      const auto lo = static_cast<std::size_t>(t.start[k]);
      t.buckets[k] = {code_light[lo], code_light[lo + 1],
                      lo + 2 <= 255 ? code_light[lo + 2] : code_light[255], t.start[k]};
    }
  }
  t.rows = {!one_step                            ? OtherRows::Kind::generic
            : t.kernel == DitherKernel::portable ? OtherRows::Kind::packed
                                                 : OtherRows::Kind::packed_avx2,
            &t.tables,
            t.buckets.data(),
            key0,
            bottom,
            top};
  t.window = {code_light.data(),
              t.window_next.data(),
              t.code_step.data(),
              t.start.data(),
              key0,
              static_cast<std::uint32_t>(t.start.size())};
}

RowDitherer::~RowDitherer() = default;

std::size_t RowDitherer::row(const float* in, std::uint8_t* out, int y, int stream) {
  return row_part(in, out, y, 0, width_, stream);
}

std::size_t RowDitherer::row_part(const float* in, std::uint8_t* out, int y, int x0, int n,
                                  int stream) {
  Tables& t = *t_;
  if (x0 < 0 || x0 % kN != 0 || n < 0 || x0 + n > width_) {
    throw std::invalid_argument("dither: a row part starts at a multiple of 64 inside the row");
  }
  // (x0 a multiple of the tile: the part's thresholds start where the row's do.)
  const float* row_threshold = &t.threshold[static_cast<std::size_t>(y & (kN - 1)) * kN];
  // A row whose blocks mostly left their windows (noise, fine texture) sends the next rows of its
  // stream straight to the other rows, trying the windows again every 8th row.
  bool& pay = t.windows_pay[static_cast<std::size_t>(std::clamp(stream, 0, 2))];
  // The windows pay while fewer than a quarter of a row's pairs of blocks are handed on.
  const bool wide = t.kernel == DitherKernel::avx512;
  if ((wide || t.kernel == DitherKernel::avx2) && (pay || y % 8 == 0)) {
    int handed_on = 0;
    const std::size_t count = (wide ? dither_row_window_avx512 : dither_row_window_avx2)(
        in, out, n, row_threshold, t.window, t.rows, handed_on);
    pay = 4 * handed_on < n / (wide ? 32 : 16);
    return count;
  }
  return t.rows.row(in, out, n, row_threshold);
}

std::size_t dither_to_8bit(std::span<const float> luminance, int width, int height,
                           const Eotf& eotf, std::uint64_t frame, std::span<std::uint8_t> out,
                           DitherKernel kernel) {
  if (width <= 0 || height <= 0 ||
      luminance.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) ||
      out.size() != luminance.size()) {
    throw std::invalid_argument("dither: frame and output must both be width × height");
  }
  RowDitherer rows(eotf, frame, width, kernel);
  std::size_t out_of_range = 0;
  for (int y = 0; y < height; ++y) {
    out_of_range += rows.row(&luminance[static_cast<std::size_t>(y) * width],
                             &out[static_cast<std::size_t>(y) * width], y);
  }
  return out_of_range;
}

namespace {

// Three planes of codes to R, G, B bytes, a pixel after another.
void interleave_portable(const std::uint8_t* r, const std::uint8_t* g, const std::uint8_t* b,
                         std::uint8_t* out, std::size_t n) {
  for (std::size_t x = 0; x < n; ++x) {
    out[3 * x] = r[x], out[3 * x + 1] = g[x], out[3 * x + 2] = b[x];
  }
}

// The same, 16 pixels at a time: each of the 48 output bytes is byte p / 3 of plane p % 3, three
// byte shuffles a plane (a lane's bytes of the other planes shuffled to zero) and their union.
[[gnu::target("ssse3")]] void interleave_ssse3(const std::uint8_t* r, const std::uint8_t* g,
                                               const std::uint8_t* b, std::uint8_t* out,
                                               std::size_t n) {
  alignas(16) static const std::array<std::array<std::array<std::int8_t, 16>, 3>, 3> masks = [] {
    std::array<std::array<std::array<std::int8_t, 16>, 3>, 3> m{};
    for (int plane = 0; plane < 3; ++plane) {
      for (int part = 0; part < 3; ++part) {
        for (int j = 0; j < 16; ++j) {
          const int p = 16 * part + j;
          m[plane][part][j] = p % 3 == plane ? static_cast<std::int8_t>(p / 3) : std::int8_t{-128};
        }
      }
    }
    return m;
  }();
  std::size_t x = 0;
  for (; x + 16 <= n; x += 16) {
    const __m128i planes[3] = {_mm_loadu_si128(reinterpret_cast<const __m128i*>(r + x)),
                               _mm_loadu_si128(reinterpret_cast<const __m128i*>(g + x)),
                               _mm_loadu_si128(reinterpret_cast<const __m128i*>(b + x))};
    for (int part = 0; part < 3; ++part) {
      __m128i v = _mm_setzero_si128();
      for (int plane = 0; plane < 3; ++plane) {
        const __m128i mask =
            _mm_load_si128(reinterpret_cast<const __m128i*>(masks[plane][part].data()));
        v = _mm_or_si128(v, _mm_shuffle_epi8(planes[plane], mask));
      }
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out + 3 * x + 16 * part), v);
    }
  }
  interleave_portable(r + x, g + x, b + x, out + 3 * x, n - x);
}

// The same, 64 pixels at a time with AVX-512 VBMI's byte permutes: output byte p of a 64-byte
// part is byte p / 3 of plane p % 3 — R and G by one two-table permute, B merged in by a second.
struct InterleaveIndices {
  std::array<std::array<std::uint8_t, 64>, 3> rg{}, b{};
  std::array<std::uint64_t, 3> b_lanes{};
};
constexpr InterleaveIndices kInterleave = [] {
  InterleaveIndices t;
  for (std::size_t part = 0; part < 3; ++part) {
    for (std::size_t j = 0; j < 64; ++j) {
      const std::size_t p = 64 * part + j, plane = p % 3, at = p / 3;
      // Two tables: indices 0..63 read R, 64..127 read G.
      t.rg[part][j] = static_cast<std::uint8_t>(plane == 1 ? 64 + at : at);
      t.b[part][j] = static_cast<std::uint8_t>(at);
      if (plane == 2) t.b_lanes[part] |= std::uint64_t{1} << j;
    }
  }
  return t;
}();

[[gnu::target("avx512f,avx512bw,avx512vbmi")]] void interleave_avx512vbmi(const std::uint8_t* r,
                                                                          const std::uint8_t* g,
                                                                          const std::uint8_t* b,
                                                                          std::uint8_t* out,
                                                                          std::size_t n) {
  __m512i rg[3], bi[3];
  for (std::size_t part = 0; part < 3; ++part) {
    rg[part] = _mm512_loadu_si512(kInterleave.rg[part].data());
    bi[part] = _mm512_loadu_si512(kInterleave.b[part].data());
  }
  std::size_t x = 0;
  for (; x + 64 <= n; x += 64) {
    const __m512i pr = _mm512_loadu_si512(r + x), pg = _mm512_loadu_si512(g + x),
                  pb = _mm512_loadu_si512(b + x);
    for (std::size_t part = 0; part < 3; ++part) {
      const __m512i v = _mm512_mask_permutexvar_epi8(_mm512_permutex2var_epi8(pr, rg[part], pg),
                                                     kInterleave.b_lanes[part], bi[part], pb);
      _mm512_storeu_si512(out + 3 * x + 64 * part, v);
    }
  }
  interleave_ssse3(r + x, g + x, b + x, out + 3 * x, n - x);
}

void interleave(const std::uint8_t* r, const std::uint8_t* g, const std::uint8_t* b,
                std::uint8_t* out, std::size_t n) {
  static const bool vbmi = __builtin_cpu_supports("avx512vbmi") &&
                           __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512f");
  static const bool ssse3 = __builtin_cpu_supports("ssse3");
  if (vbmi) {
    interleave_avx512vbmi(r, g, b, out, n);
  } else if (ssse3) {
    interleave_ssse3(r, g, b, out, n);
  } else {
    interleave_portable(r, g, b, out, n);
  }
}

}  // namespace

VideoColourMap VideoColourMap::of(const ColourSpace& space) {
  VideoColourMap m;
  const glm::dvec3 white = space.xyz_to_rgb * chroma_white();
  m.neutral_is_grey = true;
  for (int c = 0; c < 3; ++c) {
    // A D65 display's white: 1 up to the matrix inverse's rounding, and exactly 1 here, so that a
    // neutral pixel's channels are its luminance, bit for bit.
    const bool one = std::fabs(white[c] - 1.0) < 1e-9;
    m.white[c] = one ? 1.0f : static_cast<float>(white[c]);
    m.neutral_is_grey = m.neutral_is_grey && one;
    // ΔX and ΔZ's columns of XYZ → RGB: (X, Y, Z) = Y w_xyz + (ΔX, 0, ΔZ).
    m.from_x[c] = static_cast<float>(space.xyz_to_rgb[0][c]);
    m.from_z[c] = static_cast<float>(space.xyz_to_rgb[2][c]);
  }
  return m;
}

void channel_row(const HdrFrame& frame, const VideoColourMap& map, int channel, int y, float* out) {
  const auto w = static_cast<std::size_t>(frame.width());
  const auto c = static_cast<std::size_t>(channel);
  const float* lum = &frame.luminance()[static_cast<std::size_t>(y) * w];
  const float wc = map.white[c], ax = map.from_x[c], az = map.from_z[c];
  if (!frame.row_has_colour(y)) {
    for (std::size_t x = 0; x < w; ++x) out[x] = lum[x] * wc;
    return;
  }
  const float* px = &frame.chroma_x()[static_cast<std::size_t>(y) * w];
  const float* pz = &frame.chroma_z()[static_cast<std::size_t>(y) * w];
  // Multiplies and adds in this order, no fused multiply-add (the GPU path's own).
  for (std::size_t x = 0; x < w; ++x) {
    const float a = lum[x] * wc, b = ax * px[x], d = az * pz[x];
    out[x] = (a + b) + d;
  }
}

namespace {

// The three channels' values of a coloured row in one pass over its Y, ΔX and ΔZ (channel_row's
// arithmetic, the same bits: a product each and two sums in that order, no fused multiply-add).
void colour_rows_portable(const float* lum, const float* px, const float* pz,
                          const VideoColourMap& m, std::size_t n, float* r, float* g, float* b) {
  float* out[3] = {r, g, b};
  for (std::size_t c = 0; c < 3; ++c) {
    const float wc = m.white[c], ax = m.from_x[c], az = m.from_z[c];
    float* o = out[c];
    for (std::size_t x = 0; x < n; ++x) {
      const float a = lum[x] * wc, bx = ax * px[x], d = az * pz[x];
      o[x] = (a + bx) + d;
    }
  }
}

[[gnu::target("avx512f")]] void colour_rows_avx512(const float* lum, const float* px,
                                                   const float* pz, const VideoColourMap& m,
                                                   std::size_t n, float* r, float* g, float* b,
                                                   std::size_t ahead) {
  float* out[3] = {r, g, b};
  __m512 w[3], ax[3], az[3];
  for (int c = 0; c < 3; ++c) {
    w[c] = _mm512_set1_ps(m.white[static_cast<std::size_t>(c)]);
    ax[c] = _mm512_set1_ps(m.from_x[static_cast<std::size_t>(c)]);
    az[c] = _mm512_set1_ps(m.from_z[static_cast<std::size_t>(c)]);
  }
  std::size_t x = 0;
  for (; x + 16 <= n; x += 16) {
    // The next part's lines asked for now, to arrive while this part is dithered (addresses
    // only: a prefetch never faults, past the frame's end included).
    for (const float* plane : {lum, px, pz}) {
      const std::uintptr_t line = reinterpret_cast<std::uintptr_t>(plane + x) + 4 * ahead;
      _mm_prefetch(reinterpret_cast<const char*>(line), _MM_HINT_T0);
    }
    const __m512 l = _mm512_loadu_ps(lum + x), cx = _mm512_loadu_ps(px + x),
                 cz = _mm512_loadu_ps(pz + x);
    for (int c = 0; c < 3; ++c) {
      const __m512 a = _mm512_mul_ps(l, w[c]), bx = _mm512_mul_ps(ax[c], cx),
                   d = _mm512_mul_ps(az[c], cz);
      _mm512_storeu_ps(out[c] + x, _mm512_add_ps(_mm512_add_ps(a, bx), d));
    }
  }
  if (x < n) colour_rows_portable(lum + x, px + x, pz + x, m, n - x, r + x, g + x, b + x);
}

// `ahead`: how far ahead (floats) the next part starts, whose lines are prefetched.
void colour_rows(const float* lum, const float* px, const float* pz, const VideoColourMap& m,
                 std::size_t n, float* r, float* g, float* b, std::size_t ahead) {
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  if (avx512) {
    colour_rows_avx512(lum, px, pz, m, n, r, g, b, ahead);
  } else {
    colour_rows_portable(lum, px, pz, m, n, r, g, b);
  }
}

}  // namespace

std::uint8_t preview_code(const Eotf& eotf, float value) {
  const double v = std::isfinite(value) ? value : 0.0;
  return static_cast<std::uint8_t>(std::lround(255.0 * eotf.drive(CandelaPerM2(v))));
}

PreviewCodes::PreviewCodes(const Eotf& eotf) {
  // The code only rises with the value (drive is monotone, and so are the scaling and the
  // rounding), and non-negative floats order as their bits: each code's first float by bisection
  // of the bits, 0 to the largest finite float.
  first_[0] = -std::numeric_limits<float>::infinity();
  const std::uint32_t largest = std::bit_cast<std::uint32_t>(std::numeric_limits<float>::max());
  const int top = preview_code(eotf, std::numeric_limits<float>::max());
  for (int c = 1; c < 256; ++c) {
    if (top < c) {
      first_[static_cast<std::size_t>(c)] = std::numeric_limits<float>::infinity();
      continue;
    }
    std::uint32_t lo = 0, hi = largest;  // code(lo) may be below c, code(hi) is not
    while (lo < hi) {
      const std::uint32_t mid = lo + (hi - lo) / 2;
      if (preview_code(eotf, std::bit_cast<float>(mid)) >= c) {
        hi = mid;
      } else {
        lo = mid + 1;
      }
    }
    first_[static_cast<std::size_t>(c)] = std::bit_cast<float>(hi);
  }
}

std::uint8_t PreviewCodes::operator()(float value) const {
  const float v = std::isfinite(value) ? value : 0.0f;
  // The largest code whose first float is at or below v: eight halvings, no branch.
  std::size_t c = 0;
  for (std::size_t step = 128; step > 0; step >>= 1) c += first_[c + step] <= v ? step : 0;
  return static_cast<std::uint8_t>(c);
}

namespace {

// The same code with AVX-512: of the 16 codes 0, 16, .., 240 the count whose first float is at
// or below v gives the block of 16 codes, and the count in that block the code (the first floats
// rise with the code, so a count is the search's answer).
[[gnu::target("avx512f,popcnt")]] void preview_row_avx512(const float* first, const float* in,
                                                          std::uint8_t* out, std::size_t n,
                                                          std::size_t stride) {
  alignas(64) float every16th[16];
  for (int k = 0; k < 16; ++k) every16th[k] = first[16 * k];
  const __m512 blocks = _mm512_load_ps(every16th);
  for (std::size_t x = 0; x < n; ++x) {
    const float v = std::isfinite(in[x]) ? in[x] : 0.0f;
    const __m512 vv = _mm512_set1_ps(v);
    const int block = __builtin_popcount(_mm512_cmp_ps_mask(blocks, vv, _CMP_LE_OQ)) - 1;
    const int within =
        __builtin_popcount(_mm512_cmp_ps_mask(_mm512_loadu_ps(first + 16 * block), vv, _CMP_LE_OQ));
    out[x * stride] = static_cast<std::uint8_t>(16 * block + within - 1);
  }
}

}  // namespace

void PreviewCodes::row(const float* in, std::uint8_t* out, std::size_t n,
                       std::size_t stride) const {
  static const bool avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("popcnt");
  if (avx512) {
    preview_row_avx512(first_.data(), in, out, n, stride);
    return;
  }
  for (std::size_t x = 0; x < n; ++x) out[x * stride] = (*this)(in[x]);
}

std::vector<std::uint8_t> preview_rgb8(const HdrFrame& frame, const DisplayProfile& display) {
  const auto w = static_cast<std::size_t>(frame.width());
  const VideoColourMap map = VideoColourMap::of(display.colour_space());
  std::vector<std::uint8_t> out(3 * w * static_cast<std::size_t>(frame.height()));
  std::vector<float> values(w);
  const std::array<PreviewCodes, 3> codes = {PreviewCodes(display.channel_eotf(0)),
                                             PreviewCodes(display.channel_eotf(1)),
                                             PreviewCodes(display.channel_eotf(2))};
  for (int y = 0; y < frame.height(); ++y) {
    for (int c = 0; c < 3; ++c) {
      channel_row(frame, map, c, y, values.data());
      codes[static_cast<std::size_t>(c)].row(
          values.data(), &out[3 * static_cast<std::size_t>(y) * w + static_cast<std::size_t>(c)], w,
          3);
    }
  }
  return out;
}

std::size_t dither_to_rgb8(const HdrFrame& frame, const DisplayProfile& display,
                           std::uint64_t frame_number, std::span<std::uint8_t> out,
                           DitherKernel kernel) {
  const int width = frame.width(), height = frame.height();
  const auto w = static_cast<std::size_t>(width);
  if (out.size() != 3 * w * static_cast<std::size_t>(height)) {
    throw std::invalid_argument("dither: the RGB video must have 3 bytes a pixel of the frame");
  }
  const VideoColourMap map = VideoColourMap::of(display.colour_space());
  // Channels that share the EOTF share the tables: one ditherer, or one a channel.
  const bool shared_eotf = !display.channel_eotfs.has_value();
  std::array<std::unique_ptr<RowDitherer>, 3> channel;
  channel[0] = std::make_unique<RowDitherer>(display.channel_eotf(0), frame_number, width, kernel);
  for (int c = 1; c < 3; ++c) {
    if (!shared_eotf) {
      channel[c] =
          std::make_unique<RowDitherer>(display.channel_eotf(c), frame_number, width, kernel);
    }
  }
  const auto ditherer = [&](int c) -> RowDitherer& {
    return shared_eotf ? *channel[0] : *channel[static_cast<std::size_t>(c)];
  };
  std::array<std::vector<float>, 3> values;
  for (auto& v : values) v.resize(w);
  std::array<std::vector<std::uint8_t>, 3> codes;
  for (auto& c : codes) c.resize(w);
  const std::span<const float> y_plane = frame.luminance();
  std::size_t clamped = 0;
  for (int y = 0; y < height; ++y) {
    const float* lum = &y_plane[static_cast<std::size_t>(y) * w];
    std::uint8_t* dst = &out[3 * w * static_cast<std::size_t>(y)];
    if (!frame.row_has_colour(y) && map.neutral_is_grey && shared_eotf) {
      // Neutral on a D65 display: R = G = B = Y, one dither for the three.
      clamped += 3 * ditherer(0).row(lum, codes[0].data(), y);
      interleave(codes[0].data(), codes[0].data(), codes[0].data(), dst, w);
      continue;
    }
    if (frame.row_has_colour(y)) {
      // In parts of kPart pixels, each through values, three dithers and the interleave while
      // its planes are in the first-level cache, so the reads of the next part stream in
      // between.
      constexpr std::size_t kPart = 512;
      const std::size_t at = static_cast<std::size_t>(y) * w;
      for (std::size_t x0 = 0; x0 < w; x0 += kPart) {
        const std::size_t n = std::min(kPart, w - x0);
        colour_rows(lum + x0, &frame.chroma_x()[at + x0], &frame.chroma_z()[at + x0], map, n,
                    values[0].data(), values[1].data(), values[2].data(), n);
        for (int c = 0; c < 3; ++c) {
          const auto k = static_cast<std::size_t>(c);
          clamped += ditherer(c).row_part(values[k].data(), codes[k].data(), y,
                                          static_cast<int>(x0), static_cast<int>(n), c);
        }
        interleave(codes[0].data(), codes[1].data(), codes[2].data(), dst + 3 * x0, n);
      }
      continue;
    } else {
      for (int c = 0; c < 3; ++c) {
        channel_row(frame, map, c, y, values[static_cast<std::size_t>(c)].data());
      }
    }
    for (int c = 0; c < 3; ++c) {
      const auto k = static_cast<std::size_t>(c);
      clamped += ditherer(c).row(values[k].data(), codes[k].data(), y, c);
    }
    interleave(codes[0].data(), codes[1].data(), codes[2].data(), dst, w);
  }
  return clamped;
}

}  // namespace caligo::raster
