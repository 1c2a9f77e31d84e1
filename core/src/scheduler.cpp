#include "caligo/core/scheduler.hpp"

#include <immintrin.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <thread>
#include <utility>

#include "caligo/core/atmosphere.hpp"

namespace caligo {
namespace {

constexpr int kMaxChannels = 16;
// Lights that coalesce are evaluated down to this fraction of the cull ratio: a group of up to
// a thousand such lights could reach it together.
constexpr double kCoalesceFloor = 1e-3;

// e^x for x <= 0 in single precision, written so that the compiler can vectorise the loop that
// calls it: x = n ln 2 + r with |r| <= ln2/2 (Cody-Waite split of ln 2), e^r by its Taylor
// polynomial to r⁶ (relative error < 2e-7, float's own precision), 2^n put into the exponent.
// Below -87 (e^x < 1.6e-38) the result is 0, as an illuminance that small is.
inline float exp_nonpositive(float x) {
  const float clamped = x < -87.0f ? -87.0f : x;
  const float n = (clamped * 1.44269504f + 12582912.0f) - 12582912.0f;  // round to nearest
  const float r = (clamped - n * 0.693145752f) - n * 1.42860677e-6f;
  const float p =
      1.0f + r * (1.0f + r * (0.5f + r * (1.0f / 6 +
                                          r * (1.0f / 24 + r * (1.0f / 120 + r * (1.0f / 720))))));
  const std::int32_t bits = (static_cast<std::int32_t>(n) + 127) << 23;
  const float scale = std::bit_cast<float>(bits);
  return x < -87.0f ? 0.0f : p * scale;
}

// Per-definition constants of a frame.
struct DefinitionFrame {
  float intensity_cd;  // rated intensity at the frame's step
  float inv_tan_h[3], inv_tan_v[3];
  bool omni;
  // The elevation sector (lightpoint.hpp) as a band of elevations: the sines of its lower angle
  // (the eye at or above it) and its upper one (the eye below it); -2 and 2 for no bound (a
  // sector above an angle has no upper bound, one below no lower, no sector neither).
  float sector_low_sin, sector_high_sin;
};

struct ChannelFrame {
  float rx, ry, rz, ux, uy, uz, fx, fy, fz;
  float inv_tan_h, inv_tan_v;  // 1 / tan of the half fields of view
};

// The light arrays the kernel reads, and the per-light results it writes.
struct KernelArrays {
  const float *x, *y, *z;  // relative to the centre of the light's grid cell
  const float *fx, *fy, *fz, *rx, *ry, *ux, *uy, *uz;
};

// Results of one block of lights: small enough to stay in the first-level cache between the
// vectorised pass that writes it and the scalar pass that reads it, so that per-light results
// never travel to memory.
constexpr std::uint32_t kBlock = 256;
struct BlockResults {
  float visibility[kBlock], intensity[kBlock], range[kBlock];
  std::uint32_t channel[kBlock];       // drawing channel + 1, 0 = in no frustum
  float ndc_x[kBlock], ndc_y[kBlock];  // in that channel, -1..1 (y up)
  std::uint32_t drawn[kBlock + 16];    // indices into the block (pass 2; room for a vector)
  std::uint32_t in_view;               // lights of the block inside a frustum
};

struct KernelFrame {
  double eye_x, eye_y, eye_z;  // world
  float sigma, inv_threshold, cull_ratio;
  // Fog with height (FrameConditions::fog): heights above the ground, σ in the layer and above,
  // its top, the transition's scale and its inverse, the column C(z) at the eye.
  float fog_ground = 0, eye_height = 0, fog_sigma = 0, air_sigma = 0, top = 0, scale = 1,
        inv_scale = 1, eye_column = 0;
  bool linear = false;
};

// The layered fog's column C(z) = ∫₀^z σ dz′ and σ(z) in single precision, branch-free (the
// expressions of FogProfile::column and sigma_at, which is the reference).
[[gnu::always_inline]] inline float layered_column(const KernelFrame& f, float z) {
  const float d = std::max(z - f.top, 0.0f), below = f.fog_sigma * std::min(z, f.top);
  const float ds = f.fog_sigma - f.air_sigma;
  const float within = std::min(d, f.scale);
  const float linear = below + f.fog_sigma * within - ds * within * within * (0.5f * f.inv_scale) +
                       f.air_sigma * (d - within);
  const float exponential =
      below + f.air_sigma * d + ds * f.scale * (1.0f - exp_nonpositive(-d * f.inv_scale));
  return f.linear ? linear : exponential;
}
[[gnu::always_inline]] inline float layered_sigma(const KernelFrame& f, float z) {
  const float d = std::max(z - f.top, 0.0f), ds = f.fog_sigma - f.air_sigma;
  const float linear = f.fog_sigma - ds * std::min(d * f.inv_scale, 1.0f);
  const float exponential = f.air_sigma + ds * exp_nonpositive(-d * f.inv_scale);
  return f.linear ? linear : exponential;
}
// The mean σ along the line from a light at height z to the eye: (C(eye) − C(z)) / (eye − z), σ
// at the midpoint where the two heights are within 5 cm (the difference would lose float's
// digits; the midpoint's error, σ″ dz² / 24, is below 1e-5 σ there), σ_fog exactly where both
// lie in the layer.
[[gnu::always_inline]] inline float layered_mean_sigma(const KernelFrame& f, float z) {
  const float dz = f.eye_height - z;
  const float slope = (f.eye_column - layered_column(f, z)) / (std::fabs(dz) > 0.05f ? dz : 1.0f);
  const float mid = layered_sigma(f, 0.5f * (f.eye_height + z));
  const float mean = std::fabs(dz) > 0.05f ? slope : mid;
  return ((f.eye_height <= f.top) & (z <= f.top)) ? f.fog_sigma : mean;
}

// Pass 1 over lights [begin, end) of one definition: beam, Allard, visibility, frusta. Plain
// float arithmetic on arrays with the channel count fixed at compile time, no calls and no
// branches, so that the loop vectorises. kChannels = 0: any count up to 16 (not vectorised).
template <int kChannels, bool kLayered>
[[gnu::always_inline]] inline void evaluate_lights_restrict(
    const float* __restrict px, const float* __restrict py, const float* __restrict pz,
    const float* __restrict fx, const float* __restrict fy, const float* __restrict fz,
    const float* __restrict rx, const float* __restrict ry, const float* __restrict ux,
    const float* __restrict uy, const float* __restrict uz, float* __restrict out_v,
    float* __restrict out_i, float* __restrict out_r, std::uint32_t* __restrict out_channel,
    float* __restrict out_nx, float* __restrict out_ny, std::uint32_t& in_view_count,
    const KernelFrame& f, const DefinitionFrame& d, const ChannelFrame* channels, int channel_count,
    double cell_x, double cell_y, std::uint32_t begin, std::uint32_t end) {
  std::uint32_t in_view = 0;
  const float i0 = d.intensity_cd;
  const float h1 = d.inv_tan_h[0], h2 = d.inv_tan_h[1], h3 = d.inv_tan_h[2];
  const float v1 = d.inv_tan_v[0], v2 = d.inv_tan_v[1], v3 = d.inv_tan_v[2];
  const bool omni = d.omni;
  const float sector_low = d.sector_low_sin, sector_high = d.sector_high_sin;
  const int nch = kChannels > 0 ? kChannels : channel_count;
  // The eye relative to the cell centre: the large coordinates cancel here, once per run, in
  // double; per light only float offsets of at most a cell remain.
  const float eye_x = static_cast<float>(f.eye_x - cell_x);
  const float eye_y = static_cast<float>(f.eye_y - cell_y);
  const float eye_z = static_cast<float>(f.eye_z);
  const float sigma = f.sigma, inv_threshold = f.inv_threshold;
  // One channel: its axes toward the light (the light as seen from the eye is -v), the right and
  // up axes over the tangents of the half fields.
  ChannelFrame one{};
  if constexpr (kChannels == 1) {
    const ChannelFrame& c = channels[0];
    one = {-c.rx * c.inv_tan_h,
           -c.ry * c.inv_tan_h,
           -c.rz * c.inv_tan_h,
           -c.ux * c.inv_tan_v,
           -c.uy * c.inv_tan_v,
           -c.uz * c.inv_tan_v,
           -c.fx,
           -c.fy,
           -c.fz,
           1.0f,
           1.0f};
  }
  for (std::size_t k = begin; k < end; ++k) {
    // From the light to the eye.
    const float vx = eye_x - px[k];
    const float vy = eye_y - py[k];
    const float vz = eye_z - pz[k];
    const float r2 = std::max(vx * vx + vy * vy + vz * vz, 1e-6f);
    const float r = std::sqrt(r2);
    const float fc = vx * fx[k] + vy * fy[k] + vz * fz[k];
    const float rc = vx * rx[k] + vy * ry[k];
    const float uc = vx * ux[k] + vy * uy[k] + vz * uz[k];
    // Beam, with the expressions of BeamPattern::fraction: from the tangent-plane coordinates
    // x = r/f and y = u/|(f, r)|, squared (no square roots). The squared elliptical radii against
    // the three curves are s_k = x² H_k + y² V_k = N_k / D over the common denominator
    // D = f²(f² + r²), so every comparison with a curve is N_k <= D, and the piece the direction
    // falls in is one ratio P / Q of products, whose division joins Allard's 1/R²: one division
    // per light instead of three (a division costs several multiplications' time).
    // Clamped at 89.99° off axis (past any beam's 10 % curve) so that no product below underflows.
    const float fpos = std::max(fc, 1e-4f * r);
    // A power of two within a factor 2 of 1/R²: scaling by it is exact, and keeps the products
    // below inside float's range at any distance.
    const float q =
        std::bit_cast<float>((254 << 23) - (std::bit_cast<std::int32_t>(r2) & 0x7f800000));
    const float f2 = fpos * fpos * q, rc2 = rc * rc * q, uc2 = uc * uc * q;
    const float horizontal2 = f2 + rc2;
    const float dd = f2 * horizontal2;                  // D
    const float xh = rc2 * horizontal2, yv = uc2 * f2;  // x² D and y² D
    const float n1 = xh * (h1 * h1) + yv * (v1 * v1);
    const float n2 = xh * (h2 * h2) + yv * (v2 * v2);
    const float n3 = xh * (h3 * h3) + yv * (v3 * v3);
    const bool in2 = n2 <= dd, in3 = n3 <= dd;
    // Between the main and 50 % curves: 1 - 0.5 s2(s1 - 1)/(s1 - s2); between the 50 % and
    // 10 % curves: 0.5 - 0.4 s3(s2 - 1)/(s2 - s3); beyond: 0.1 max(2s2 - s3 - s2s3, 0)/(s2 - s3);
    // each multiplied through by D². With (a, b) the curves the direction lies between, (N2, N1)
    // inside the 50 % curve and (N3, N2) outside it, the denominator is D (b - a) for all three
    // and the numerators a (b - D) and, beyond, b (D - a) + D (b - a) (in2 implies in3: the
    // curves are nested, N3 < N2 < N1).
    const float base = in2 ? 1.0f : (in3 ? 0.5f : 0.0f);
    const float scale = in2 ? -0.5f : (in3 ? -0.4f : 0.1f);
    const float a = in2 ? n2 : n3, b = in2 ? n1 : n2;
    const float span = dd * (b - a);
    const float num = in3 ? a * (b - dd) : std::max(b * (dd - a) + span, 0.0f);
    const float den = std::max(span, 1e-30f);
    // Whole values: inside the main curve 1, behind the light 0, an omnidirectional light 1.
    const bool whole = (n1 <= dd) | !(fc > 0.0f) | omni;
    const float whole_fraction = ((fc > 0.0f) | omni) ? 1.0f : 0.0f;
    const float p = whole ? whole_fraction : std::max(base * den + scale * num, 0.0f);
    const float inv = 1.0f / ((whole ? 1.0f : den) * r2);
    // The sector: the eye is at or above the angle θ seen from the light where vz >= r sin θ (the
    // elevation's sine is vz / r); a select, no branch.
    const bool in_sector = (vz >= sector_low * r) & (vz < sector_high * r);
    const float i0k = in_sector ? i0 : 0.0f;
    const float intensity = whole ? i0k * p : i0k * p * (inv * r2);
    float tau = sigma * r;
    if constexpr (kLayered) tau = layered_mean_sigma(f, pz[k] - f.fog_ground) * r;
    const float e = i0k * p * exp_nonpositive(-tau) * inv;  // Allard
    // Outputs are indexed from `begin`: the caller's block buffer.
    out_i[k - begin] = intensity;
    out_v[k - begin] = e * inv_threshold;
    out_r[k - begin] = r;
    // Channels: the light as seen from the eye is -v. Of the channels whose frustum holds it,
    // the one whose centre it is nearest draws it (so a light in an overlap is drawn once).
    // Bitwise & rather than &&, selects rather than ifs, and the channels unrolled at compile
    // time: no branches in the loop.
    std::uint32_t best = 0;  // channel + 1; 0 = in no frustum
    float best_centrality = 3.0e38f, best_nx = 0.0f, best_ny = 0.0f;
    const auto consider = [&](int c) {
      if constexpr (kChannels == 1) {
        // One channel: inside or not, by multiplications (the field's tangents folded into the
        // axes once, before the loop); pass 2 finds the screen position.
        const float z1 = vx * one.fx + vy * one.fy + vz * one.fz;
        const float x1 = vx * one.rx + vy * one.ry + vz * one.rz;
        const float y1 = vx * one.ux + vy * one.uy + vz * one.uz;
        const bool take = (static_cast<int>(z1 > 1e-3f) & static_cast<int>(std::fabs(x1) <= z1) &
                           static_cast<int>(std::fabs(y1) <= z1)) != 0;
        best = take ? 1u : 0u;
      } else {
        const ChannelFrame& ch = channels[c];
        const float zc = -(vx * ch.fx + vy * ch.fy + vz * ch.fz);
        const float xc = -(vx * ch.rx + vy * ch.ry + vz * ch.rz);
        const float yc = -(vx * ch.ux + vy * ch.uy + vz * ch.uz);
        const float inv_z = 1.0f / std::max(zc, 1e-3f);
        const float nx = xc * inv_z * ch.inv_tan_h;
        const float ny = yc * inv_z * ch.inv_tan_v;
        const float centrality = nx * nx + ny * ny;
        const bool take = (static_cast<int>(zc > 1e-3f) & static_cast<int>(std::fabs(nx) <= 1.0f) &
                           static_cast<int>(std::fabs(ny) <= 1.0f) &
                           static_cast<int>(centrality < best_centrality)) != 0;
        best = take ? static_cast<std::uint32_t>(c + 1) : best;
        best_centrality = take ? centrality : best_centrality;
        best_nx = take ? nx : best_nx;
        best_ny = take ? ny : best_ny;
      }
    };
    if constexpr (kChannels > 0) {
      [&]<int... C>(std::integer_sequence<int, C...>) {
        (consider(C), ...);
      }
      (std::make_integer_sequence<int, kChannels>{});
    } else {
      for (int c = 0; c < nch; ++c) consider(c);
    }
    // Only the lights bright enough to draw keep their channel; the others count as in view.
    in_view += best != 0 ? 1u : 0u;
    out_channel[k - begin] = out_v[k - begin] >= f.cull_ratio ? best : 0u;
    if constexpr (kChannels != 1) {
      out_nx[k - begin] = best_nx;
      out_ny[k - begin] = best_ny;
    }
  }
  in_view_count = in_view;
}

// The arrays as separate restrict-qualified parameters, so that the compiler knows the
// outputs alias no input and vectorises without run-time alias checks; compiled for AVX-512,
// AVX2 and the x86-64 baseline, chosen at load time by the CPU. The clones perform the same
// IEEE single-precision operations (no fused multiply-add), so every clone gives the same bits.
#define CALIGO_KERNEL(N, LAYERED, NAME)                                                           \
  [[gnu::target_clones("avx512f", "avx2", "default")]] void NAME(                                 \
      const KernelArrays& a, BlockResults& out, const KernelFrame& f, const DefinitionFrame& d,   \
      const ChannelFrame* channels, int channel_count, double cell_x, double cell_y,              \
      std::uint32_t begin, std::uint32_t end) {                                                   \
    evaluate_lights_restrict<N, LAYERED>(a.x, a.y, a.z, a.fx, a.fy, a.fz, a.rx, a.ry, a.ux, a.uy, \
                                         a.uz, out.visibility, out.intensity, out.range,          \
                                         out.channel, out.ndc_x, out.ndc_y, out.in_view, f, d,    \
                                         channels, channel_count, cell_x, cell_y, begin, end);    \
  }
CALIGO_KERNEL(0, false, evaluate_lights_0)
CALIGO_KERNEL(1, false, evaluate_lights_1)
CALIGO_KERNEL(2, false, evaluate_lights_2)
CALIGO_KERNEL(3, false, evaluate_lights_3)
CALIGO_KERNEL(4, false, evaluate_lights_4)
// In fog with height: the same with the optical depth of each line of sight.
CALIGO_KERNEL(0, true, evaluate_layered_0)
CALIGO_KERNEL(1, true, evaluate_layered_1)
CALIGO_KERNEL(2, true, evaluate_layered_2)
CALIGO_KERNEL(3, true, evaluate_layered_3)
CALIGO_KERNEL(4, true, evaluate_layered_4)
#undef CALIGO_KERNEL

// The block's lights to draw (channel != 0), their indices in order, from light `first` on after
// `n_drawn` already found. A plain loop carries the count from one light to the next (a store
// whose address waits on the previous compare); with AVX-512, sixteen lights a step through a
// compress.
std::uint32_t gather_drawn_from(const std::uint32_t* channel, std::uint32_t first, std::uint32_t n,
                                std::uint32_t* drawn, std::uint32_t n_drawn) {
  for (std::uint32_t i = first; i < n; ++i) {
    drawn[n_drawn] = i;
    n_drawn += channel[i] != 0 ? 1u : 0u;
  }
  return n_drawn;
}

std::uint32_t gather_drawn_portable(const std::uint32_t* channel, std::uint32_t n,
                                    std::uint32_t* drawn) {
  return gather_drawn_from(channel, 0, n, drawn, 0);
}

[[gnu::target("avx512f")]] std::uint32_t gather_drawn_avx512(const std::uint32_t* channel,
                                                             std::uint32_t n,
                                                             std::uint32_t* drawn) {
  std::uint32_t n_drawn = 0, i = 0;
  __m512i index = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m512i sixteen = _mm512_set1_epi32(16);
  for (; i + 16 <= n; i += 16) {
    const __mmask16 m =
        _mm512_test_epi32_mask(_mm512_loadu_si512(channel + i), _mm512_set1_epi32(-1));
    // Compressed in a register and stored whole (16 entries of room past the block): a
    // compress straight to memory is microcoded on some CPUs (AMD Zen 4).
    _mm512_storeu_si512(drawn + n_drawn, _mm512_maskz_compress_epi32(m, index));
    n_drawn += static_cast<std::uint32_t>(__builtin_popcount(m));
    index = _mm512_add_epi32(index, sixteen);
  }
  return gather_drawn_from(channel, i, n, drawn, n_drawn);
}

using GatherDrawn = std::uint32_t (*)(const std::uint32_t*, std::uint32_t, std::uint32_t*);
GatherDrawn gather_drawn_for_cpu() {
  return __builtin_cpu_supports("avx512f") ? &gather_drawn_avx512 : &gather_drawn_portable;
}

using Kernel = void (*)(const KernelArrays&, BlockResults&, const KernelFrame&,
                        const DefinitionFrame&, const ChannelFrame*, int, double, double,
                        std::uint32_t, std::uint32_t);

Kernel kernel_for(int channels, bool layered) {
  switch (channels) {
    case 1:
      return layered ? &evaluate_layered_1 : &evaluate_lights_1;
    case 2:
      return layered ? &evaluate_layered_2 : &evaluate_lights_2;
    case 3:
      return layered ? &evaluate_layered_3 : &evaluate_lights_3;
    case 4:
      return layered ? &evaluate_layered_4 : &evaluate_lights_4;
    default:
      return layered ? &evaluate_layered_0 : &evaluate_lights_0;
  }
}

// Single-linkage groups of the lights within `angle_rad` of each other on the channel (a grid of
// cells that size, each light tested against the lights of its own and the eight cells around
// it), then the lights kept whose group's summed V reaches `cull`; `out`'s visible count and
// farthest ranges by the groups' V. Deterministic: the groups do not depend on the order, and
// each group's sum runs in list order.
void coalesce_lights(std::vector<ScheduledLight>& lights, const Channel& ch, double angle_rad,
                     float cull, FrameSchedule& out) {
  const std::size_t n = lights.size();
  if (n == 0) return;
  const double focal_px = 0.5 * ch.width_px / std::tan(ch.horizontal_fov_deg * kDeg / 2.0);
  const double cell = std::max(angle_rad * focal_px, 1e-6);
  const auto cell_of = [&](const ScheduledLight& l) {
    const auto cx = static_cast<std::int64_t>(std::floor(l.screen_x_px / cell));
    const auto cy = static_cast<std::int64_t>(std::floor(l.screen_y_px / cell));
    return std::pair<std::int64_t, std::int64_t>(cx, cy);
  };
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::vector<std::pair<std::int64_t, std::int64_t>> cells(n);
  for (std::size_t i = 0; i < n; ++i) cells[i] = cell_of(lights[i]);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return cells[a] != cells[b] ? cells[a] < cells[b] : a < b;
  });
  std::vector<std::uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  const auto root = [&](std::uint32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  const double r2 = cell * cell;
  for (std::size_t i = 0; i < n; ++i) {
    const auto [cx, cy] = cells[i];
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const std::pair<std::int64_t, std::int64_t> key{cx + dx, cy + dy};
        auto it = std::lower_bound(order.begin(), order.end(), key,
                                   [&](std::uint32_t a, const auto& k) { return cells[a] < k; });
        for (; it != order.end() && cells[*it] == key; ++it) {
          const std::uint32_t j = *it;
          if (j == i) continue;
          const double ex = lights[i].screen_x_px - lights[j].screen_x_px;
          const double ey = lights[i].screen_y_px - lights[j].screen_y_px;
          if (ex * ex + ey * ey > r2) continue;
          const std::uint32_t a = root(static_cast<std::uint32_t>(i)), b = root(j);
          if (a != b) parent[std::max(a, b)] = std::min(a, b);
        }
      }
    }
  }
  std::vector<float> sum(n, 0.0f);
  for (std::size_t i = 0; i < n; ++i)
    sum[root(static_cast<std::uint32_t>(i))] += lights[i].visibility_ratio;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const float group = sum[root(static_cast<std::uint32_t>(i))];
    if (group < cull) continue;
    if (group >= 1.0f) {
      ++out.counts.visible;
      double& far = out.farthest_visible_m[static_cast<int>(lights[i].kind)];
      far = std::max(far, static_cast<double>(lights[i].range_m));
    }
    lights[kept++] = lights[i];
  }
  lights.resize(kept);
}

}  // namespace

double FrameConditions::optical_depth(double from_up_m, double to_up_m, double range_m) const {
  if (!fog) return sigma.value() * range_m;
  return fog->optical_depth(Metres(from_up_m - fog_ground_up_m), Metres(to_up_m - fog_ground_up_m),
                            Metres(range_m));
}

PerMetre FrameConditions::least_sigma(double highest_up_m) const {
  // σ falls with height, so no line between points at most this high has a mean below σ there.
  return fog ? fog->sigma_at(Metres(std::max(highest_up_m, eye.up_m) - fog_ground_up_m)) : sigma;
}

std::string_view to_string(DisplayPath p) {
  return p == DisplayPath::raster ? "raster" : "calligraphic";
}

LightpointScheduler::LightpointScheduler(const Scene& scene, std::vector<Channel> channels,
                                         SchedulerOptions options)
    : definitions_(scene.definitions), channels_(std::move(channels)), options_(options) {
  scene.validate();
  for (const LightDefinition& d : definitions_) {
    significance_.push_back(d.significance);
    calligraphic_allowed_.push_back(d.mode != DisplayMode::raster ? 1 : 0);
  }
  if (channels_.empty() || channels_.size() > kMaxChannels) {
    throw std::invalid_argument("scheduler: between 1 and 16 channels");
  }
  for (const Channel& c : channels_) c.validate();
  if (!(options_.cull_visibility_ratio > 0.0) || !std::isfinite(options_.cull_visibility_ratio)) {
    throw std::invalid_argument("scheduler: cull visibility ratio must be finite and > 0");
  }
  if (options_.threads < 1 || options_.threads > 256) {
    throw std::invalid_argument("scheduler: threads must lie in 1..256");
  }
  if (!(options_.grid_cell_m >= 1.0) || !std::isfinite(options_.grid_cell_m)) {
    throw std::invalid_argument("scheduler: grid cell must be >= 1 m");
  }
  if (!(options_.calligraphic_point_cost_s > 0.0)) {
    throw std::invalid_argument("scheduler: calligraphic point cost must be > 0");
  }

  // The grid: bounds of the lights, cells of `grid_cell_m`, grown until at most 4M cells.
  const std::vector<LightPoint>& lights = scene.lights;
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  if (!lights.empty()) {
    x0 = x1 = lights[0].east_m;
    y0 = y1 = lights[0].north_m;
  }
  for (const LightPoint& p : lights) {
    x0 = std::min(x0, p.east_m), x1 = std::max(x1, p.east_m);
    y0 = std::min(y0, p.north_m), y1 = std::max(y1, p.north_m);
  }
  cell_ = options_.grid_cell_m;
  while (((x1 - x0) / cell_ + 1) * ((y1 - y0) / cell_ + 1) > 4.0e6) cell_ *= 2.0;
  grid_x0_ = x0, grid_y0_ = y0;
  nx_ = static_cast<int>((x1 - x0) / cell_) + 1;
  ny_ = static_cast<int>((y1 - y0) / cell_) + 1;
  const auto cell_of = [&](const LightPoint& p) {
    const int ix = std::min(nx_ - 1, static_cast<int>((p.east_m - x0) / cell_));
    const int iy = std::min(ny_ - 1, static_cast<int>((p.north_m - y0) / cell_));
    return static_cast<std::size_t>(iy) * nx_ + ix;
  };

  // Order: by cell, then definition, then id (stable and deterministic).
  std::vector<std::uint32_t> order(lights.size());
  std::iota(order.begin(), order.end(), 0u);
  std::vector<std::size_t> cell(lights.size());
  for (std::size_t i = 0; i < lights.size(); ++i) cell[i] = cell_of(lights[i]);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    if (cell[a] != cell[b]) return cell[a] < cell[b];
    if (lights[a].definition != lights[b].definition) {
      return lights[a].definition < lights[b].definition;
    }
    return a < b;
  });

  const std::size_t n = lights.size();
  x_.resize(n), y_.resize(n), z_.resize(n);
  fx_.resize(n), fy_.resize(n), fz_.resize(n), rx_.resize(n), ry_.resize(n);
  ux_.resize(n), uy_.resize(n), uz_.resize(n), flash_phase_.resize(n);
  id_.resize(n), kind_.resize(n);
  cell_first_run_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const LightPoint& p = lights[order[k]];
    const BeamPattern& beam = definitions_[p.definition].beam;
    const double az = p.axis_azimuth_deg * kDeg, el = beam.elevation_setting_deg * kDeg;
    // forward along the beam axis, right horizontal, up = right × forward.
    const double f[3] = {std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el)};
    const double r[3] = {std::cos(az), -std::sin(az), 0.0};
    const double u[3] = {r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2],
                         r[0] * f[1] - r[1] * f[0]};
    const std::size_t c = cell[order[k]];
    const double cx = x0 + (static_cast<double>(c % nx_) + 0.5) * cell_;
    const double cy = y0 + (static_cast<double>(c / nx_) + 0.5) * cell_;
    x_[k] = static_cast<float>(p.east_m - cx);
    y_[k] = static_cast<float>(p.north_m - cy);
    z_[k] = static_cast<float>(p.up_m);
    highest_up_m_ = k == 0 ? p.up_m : std::max(highest_up_m_, p.up_m);
    fx_[k] = static_cast<float>(f[0]), fy_[k] = static_cast<float>(f[1]);
    fz_[k] = static_cast<float>(f[2]);
    rx_[k] = static_cast<float>(r[0]), ry_[k] = static_cast<float>(r[1]);
    ux_[k] = static_cast<float>(u[0]), uy_[k] = static_cast<float>(u[1]);
    uz_[k] = static_cast<float>(u[2]);
    flash_phase_[k] = static_cast<float>(p.flash_phase_s);
    id_[k] = p.id;
    kind_[k] = p.kind;
    if (runs_.empty() || cell[order[k - 1]] != c || runs_.back().definition != p.definition) {
      runs_.push_back(
          {static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(k + 1), p.definition, cx, cy});
    } else {
      runs_.back().end = static_cast<std::uint32_t>(k + 1);
    }
    // Runs of cells up to c start at or before this run.
    cell_first_run_[c + 1] = static_cast<std::uint32_t>(runs_.size());
  }
  // Cells without lights start where the previous cell ended.
  for (std::size_t c = 1; c < cell_first_run_.size(); ++c) {
    cell_first_run_[c] = std::max(cell_first_run_[c], cell_first_run_[c - 1]);
  }
}

double LightpointScheduler::read_all_light_arrays() const {
  // Integer arithmetic on the values' bits: associative, so the loop vectorises and the figure is
  // the memory's — a float sum would be a chain of dependent adds, slower than the memory and so
  // a floor that flatters whatever is measured against it.
  const auto b = [](const std::vector<float>& v, std::size_t k) {
    return std::bit_cast<std::uint32_t>(v[k]);
  };
  std::uint32_t acc = 0;
  for (std::size_t k = 0; k < id_.size(); ++k) {
    acc += b(x_, k) ^ b(y_, k) ^ b(z_, k) ^ b(fx_, k) ^ b(fy_, k) ^ b(fz_, k) ^ b(rx_, k) ^
           b(ry_, k) ^ b(ux_, k) ^ b(uy_, k) ^ b(uz_, k) ^ b(flash_phase_, k);
  }
  return acc;
}

double LightpointScheduler::cull_radius_m(const FrameConditions& f) const {
  const Lux cull_threshold =
      f.threshold * options_.cull_visibility_ratio * (f.coalesce_rad > 0.0 ? kCoalesceFloor : 1.0);
  double radius = 0.0;
  for (const LightDefinition& d : definitions_) {
    const Candela i = intensity_at_step(d.intensity, f.light_steps.of(d.step_group), f.step_table);
    radius =
        std::max(radius, allard_range(i, f.least_sigma(highest_up_m_), cull_threshold).value());
  }
  return radius;
}

FrameSchedule LightpointScheduler::schedule(const FrameConditions& f) const {
  FrameSchedule out;
  schedule_into(f, out);
  return out;
}

namespace {

// Stage 0: the frame's conditions, checked (std::invalid_argument).
void check_frame(const FrameConditions& f) {
  if (!std::isfinite(f.sigma.value()) || f.sigma.value() < 0.0) {
    throw std::invalid_argument("schedule: sigma must be finite and >= 0");
  }
  if (f.fog) {
    f.fog->validate();
    if (!std::isfinite(f.fog_ground_up_m)) {
      throw std::invalid_argument("schedule: the fog's ground height must be finite");
    }
  }
  if (!std::isfinite(f.coalesce_rad) || f.coalesce_rad < 0.0 || f.coalesce_rad > 0.1) {
    throw std::invalid_argument("schedule: the coalescing angle must lie in 0..0.1 rad");
  }
  if (!std::isfinite(f.threshold.value()) || !(f.threshold.value() > 0.0)) {
    throw std::invalid_argument("schedule: threshold illuminance must be finite and > 0");
  }
  if (!std::isfinite(f.eye.east_m) || !std::isfinite(f.eye.north_m) || !std::isfinite(f.eye.up_m) ||
      !std::isfinite(f.time_s) || !(f.frame_s > 0.0)) {
    throw std::invalid_argument("schedule: eye position, time and frame period must be finite");
  }
}

// A definition's constants this frame: its intensity at the frame's step, its beam's inverse
// tangents, its elevation sector as a band of sines.
DefinitionFrame definition_frame(const LightDefinition& ld, const FrameConditions& f) {
  DefinitionFrame d;
  d.intensity_cd = static_cast<float>(
      intensity_at_step(ld.intensity, f.light_steps.of(ld.step_group), f.step_table).value());
  const double a[3] = {ld.beam.main_horizontal_deg, ld.beam.half_horizontal_deg,
                       ld.beam.tenth_horizontal_deg};
  const double b[3] = {ld.beam.main_vertical_deg, ld.beam.half_vertical_deg,
                       ld.beam.tenth_vertical_deg};
  for (int k = 0; k < 3; ++k) {
    d.inv_tan_h[k] = static_cast<float>(1.0 / std::tan(a[k] * kDeg));
    d.inv_tan_v[k] = static_cast<float>(1.0 / std::tan(b[k] * kDeg));
  }
  d.omni = ld.beam.omnidirectional;
  const auto sin_of = [](double deg) { return static_cast<float>(std::sin(deg * kDeg)); };
  const std::optional<ElevationSector>& sector = ld.sector;
  d.sector_low_sin = sector && sector->above ? sin_of(sector->elevation_deg) : -2.0f;
  d.sector_high_sin = !sector             ? 2.0f
                      : !sector->above    ? sin_of(sector->elevation_deg)
                      : sector->up_to_deg ? sin_of(*sector->up_to_deg)
                                          : 2.0f;
  return d;
}

// A channel's axes from the eye and its inverse half-field tangents, in float as the kernel
// reads them.
ChannelFrame channel_frame(const EyePoint& eye, const Channel& c) {
  const ViewBasis v = channel_basis(eye, c);
  return {static_cast<float>(v.right[0]),
          static_cast<float>(v.right[1]),
          static_cast<float>(v.right[2]),
          static_cast<float>(v.up[0]),
          static_cast<float>(v.up[1]),
          static_cast<float>(v.up[2]),
          static_cast<float>(v.forward[0]),
          static_cast<float>(v.forward[1]),
          static_cast<float>(v.forward[2]),
          static_cast<float>(1.0 / std::tan(c.horizontal_fov_deg * kDeg / 2.0)),
          static_cast<float>(1.0 / std::tan(c.vertical_fov_deg * kDeg / 2.0))};
}

// The eye, the atmosphere and the layered fog as the kernel reads them.
KernelFrame kernel_frame(const FrameConditions& f, double cull_ratio) {
  KernelFrame kf{f.eye.east_m,
                 f.eye.north_m,
                 f.eye.up_m,
                 static_cast<float>(f.sigma.value()),
                 static_cast<float>(1.0 / f.threshold.value()),
                 static_cast<float>(cull_ratio)};
  if (f.fog) {
    const FogProfile& fog = *f.fog;
    kf.fog_ground = static_cast<float>(f.fog_ground_up_m);
    kf.eye_height = static_cast<float>(f.eye.up_m - f.fog_ground_up_m);
    kf.fog_sigma = static_cast<float>(fog.fog_sigma.value());
    kf.air_sigma = static_cast<float>(fog.air_sigma.value());
    kf.top = static_cast<float>(fog.top.value());
    kf.scale = static_cast<float>(fog.transition_m.value());
    kf.inv_scale = static_cast<float>(1.0 / fog.transition_m.value());
    kf.eye_column = static_cast<float>(fog.column(Metres(f.eye.up_m - f.fog_ground_up_m)));
    kf.linear = fog.transition == FogTransition::linear;
  }
  return kf;
}

// A calligraphic candidate: its budget's sort keys and its place in the raster list.
struct ScheduleCandidate {
  int significance;
  float visibility;
  std::uint32_t id, index;
};

// The budget's order: the most significant, then the brightest, then the lowest id — a total
// order, so the choice is deterministic.
bool before(const ScheduleCandidate& a, const ScheduleCandidate& b) {
  if (a.significance != b.significance) return a.significance > b.significance;
  if (a.visibility != b.visibility) return a.visibility > b.visibility;
  return a.id < b.id;
}

// Stage 4: the channel's calligraphic candidates within its budget move from its raster list to
// its calligraphic list (in raster-list order); the rest stay raster, counted as shed.
void choose_calligraphic(ChannelLights& lists, std::vector<ScheduleCandidate>& candidates,
                         double budget_s, double point_cost_s) {
  std::vector<ScheduledLight>& lights = lists.raster;
  const auto fit = static_cast<std::size_t>(std::floor(budget_s / point_cost_s + 1e-9));
  if (candidates.size() > fit) {
    // The `fit` first in that order, kept in a heap over the front of the array with the
    // weakest on top: most candidates cost one comparison with it (cheaper than nth_element
    // over them all when the budget is small); the same set, since the order is total.
    const auto heap_end = candidates.begin() + static_cast<std::ptrdiff_t>(fit);
    if (fit > 0) {
      std::make_heap(candidates.begin(), heap_end, before);
      for (auto it = heap_end; it != candidates.end(); ++it) {
        if (before(*it, candidates.front())) {
          std::pop_heap(candidates.begin(), heap_end, before);
          *(heap_end - 1) = *it;
          std::push_heap(candidates.begin(), heap_end, before);
        }
      }
    }
    lists.shed_to_raster = static_cast<int>(candidates.size() - fit);
    candidates.resize(fit);
  }
  // Move the chosen lights to the calligraphic list (in raster-list order), and fill their
  // places from the end of the raster list, highest place first: O(chosen), deterministic.
  std::sort(
      candidates.begin(), candidates.end(),
      [](const ScheduleCandidate& a, const ScheduleCandidate& b) { return a.index < b.index; });
  lists.calligraphic.reserve(candidates.size());
  for (const ScheduleCandidate& k : candidates) {
    lights[k.index].path = DisplayPath::calligraphic;
    lists.calligraphic.push_back(lights[k.index]);
  }
  for (auto it = candidates.rbegin(); it != candidates.rend(); ++it) {
    lights[it->index] = lights.back();
    lights.pop_back();
  }
  lists.calligraphic_estimated_s = static_cast<double>(lists.calligraphic.size()) * point_cost_s;
}

// The runs split into contiguous parts of about equal light counts, one per thread: part p
// holds runs [first[p], first[p + 1]).
template <class RunT>
std::vector<std::size_t> part_bounds(const std::vector<RunT>& runs, int threads) {
  std::size_t total = 0;
  for (const RunT& r : runs) total += r.end - r.begin;
  std::vector<std::size_t> first(threads + 1, runs.size());
  first[0] = 0;
  std::size_t acc = 0;
  int p = 1;
  for (std::size_t r = 0; r < runs.size() && p < threads; ++r) {
    acc += runs[r].end - runs[r].begin;
    if (acc * threads >= total * p) first[p++] = r + 1;
  }
  return first;
}

}  // namespace

// One frame's working state between the stages of schedule_into.
struct LightpointScheduler::Frame {
  explicit Frame(const FrameConditions& conditions) : f(conditions) {}
  const FrameConditions& f;
  bool coalesce = false;
  std::vector<DefinitionFrame> defs;
  std::vector<ChannelFrame> chans;
  std::vector<Run> runs;  // in reach of the eye
  KernelFrame kf;
  Kernel kernel = nullptr;
  bool gather_candidates = false;  // one channel, one part: candidates gathered in pass 2
  std::vector<float> half_width, half_height;  // pixels, per channel
};

// One block's results, reused from block to block by a thread.
struct LightpointScheduler::Block : BlockResults {};

// What one thread's part of the runs gave.
struct LightpointScheduler::Part {
  std::vector<ScheduledLight> lights;
  std::vector<ScheduleCandidate> candidates;  // calligraphic candidates, when gathered here
  FrameCounts counts;
  std::array<double, kLightKindCount> farthest{};
};

std::vector<LightpointScheduler::Run> LightpointScheduler::runs_in_reach(const EyePoint& eye,
                                                                         double radius) const {
  // The cell rows that the square around the eye covers.
  std::vector<Run> runs;
  const auto clamp_cell = [](double v, int n) {
    return static_cast<int>(std::clamp(std::floor(v), 0.0, static_cast<double>(n - 1)));
  };
  const double ex = eye.east_m - grid_x0_, ey = eye.north_m - grid_y0_;
  if (ex + radius < 0 || ey + radius < 0 || ex - radius > nx_ * cell_ ||
      ey - radius > ny_ * cell_ || id_.empty()) {
    return runs;
  }
  const int ix0 = clamp_cell((ex - radius) / cell_, nx_);
  const int ix1 = clamp_cell((ex + radius) / cell_, nx_);
  const int iy0 = clamp_cell((ey - radius) / cell_, ny_);
  const int iy1 = clamp_cell((ey + radius) / cell_, ny_);
  for (int iy = iy0; iy <= iy1; ++iy) {
    const std::size_t row = static_cast<std::size_t>(iy) * nx_;
    for (std::uint32_t r = cell_first_run_[row + ix0]; r < cell_first_run_[row + ix1 + 1]; ++r) {
      runs.push_back(runs_[r]);
    }
  }
  return runs;
}

// Stage 2: pass 1 over a block (vectorised), then pass 2 over its results while they are in
// cache: the lights in view, bright enough and lit this frame become scheduled lights.
void LightpointScheduler::evaluate_run(const Frame& w, const Run& run, Block& block,
                                       Part& part) const {
  const FrameConditions& f = w.f;
  static const GatherDrawn gather_drawn = gather_drawn_for_cpu();
  const KernelArrays arrays{x_.data(),  y_.data(),  z_.data(),  fx_.data(), fy_.data(), fz_.data(),
                            rx_.data(), ry_.data(), ux_.data(), uy_.data(), uz_.data()};
  const float threshold_lx = static_cast<float>(f.threshold.value());
  const int channel_count = static_cast<int>(w.chans.size());
  const LightDefinition& ld = definitions_[run.definition];
  const double arcmin_per_rad = 180.0 * 60.0 / kPi;
  const float lens_arcmin = static_cast<float>(ld.lens_diameter.value() * arcmin_per_rad);
  const bool flashes = ld.flash.has_value();
  const bool candidates_here = w.gather_candidates && calligraphic_allowed_[run.definition] != 0;
  const int significance = significance_[run.definition];
  const float eye_cell_x = static_cast<float>(f.eye.east_m - run.cell_x);
  const float eye_cell_y = static_cast<float>(f.eye.north_m - run.cell_y);
  const float eye_z = static_cast<float>(f.eye.up_m);
  part.counts.evaluated += static_cast<int>(run.end - run.begin);
  for (std::uint32_t b = run.begin; b < run.end; b += kBlock) {
    const std::uint32_t e = std::min(run.end, b + kBlock);
    // Pass 2 reads the ids and kinds of the drawn lights, a few scattered over most of the
    // block's cache lines, which pass 1 does not touch: ask for them now, so that they arrive
    // while the kernel runs (a third of pass 2's time was spent waiting for them).
    for (std::uint32_t k = b; k < e; k += 64 / sizeof(std::uint32_t)) {
      __builtin_prefetch(&id_[k]);
    }
    for (std::uint32_t k = b; k < e; k += 64) __builtin_prefetch(&kind_[k]);
    w.kernel(arrays, block, w.kf, w.defs[run.definition], w.chans.data(), channel_count, run.cell_x,
             run.cell_y, b, e);
    const std::uint32_t n_drawn = gather_drawn(block.channel, e - b, block.drawn);
    part.counts.in_view += static_cast<int>(block.in_view);
    for (std::uint32_t j = 0; j < n_drawn; ++j) {
      const std::uint32_t i = block.drawn[j];
      const std::uint32_t k = b + i;
      if (flashes && !ld.flash->on_during(f.time_s, f.frame_s, flash_phase_[k])) {
        ++part.counts.flash_off;
        continue;
      }
      const std::uint32_t c = block.channel[i] - 1;
      const float v_ratio = block.visibility[i];
      float nx = 0.0f, ny = 0.0f;
      if (channel_count == 1) {  // the kernel decided inside/outside only
        // The light as seen from the eye, in float as in the kernel.
        const ChannelFrame& ch = w.chans[0];
        const float dx = x_[k] - eye_cell_x, dy = y_[k] - eye_cell_y, dz = z_[k] - eye_z;
        const float inv_z = 1.0f / (dx * ch.fx + dy * ch.fy + dz * ch.fz);
        nx = (dx * ch.rx + dy * ch.ry + dz * ch.rz) * inv_z * ch.inv_tan_h;
        ny = (dx * ch.ux + dy * ch.uy + dz * ch.uz) * inv_z * ch.inv_tan_v;
      } else {
        nx = block.ndc_x[i], ny = block.ndc_y[i];
      }
      if (candidates_here) {
        part.candidates.push_back(
            {significance, v_ratio, id_[k], static_cast<std::uint32_t>(part.lights.size())});
      }
      const LightKind kind = kind_[k];
      const float range = block.range[i];
      // Made whole in registers and stored once (emplace_back would zero it first).
      part.lights.push_back({id_[k], run.definition, kind, DisplayPath::raster,
                             static_cast<std::uint16_t>(c), range, block.intensity[i],
                             v_ratio * threshold_lx, v_ratio, (nx + 1.0f) * w.half_width[c],
                             (1.0f - ny) * w.half_height[c], lens_arcmin / range});
      if (v_ratio >= 1.0f) {
        ++part.counts.visible;
        double& far = part.farthest[static_cast<int>(kind)];
        far = std::max(far, static_cast<double>(range));
      }
    }
  }
}

// Stage 3: the parts' counts summed and their lights joined in order into each channel's
// raster list (coalesced groups deciding, in flight visibility).
void LightpointScheduler::join_parts(const Frame& w, std::vector<Part>& parts,
                                     FrameSchedule& out) const {
  for (const Part& part : parts) {
    out.counts.evaluated += part.counts.evaluated;
    out.counts.in_view += part.counts.in_view;
    out.counts.visible += part.counts.visible;
    out.counts.flash_off += part.counts.flash_off;
    for (int k = 0; k < kLightKindCount; ++k) {
      out.farthest_visible_m[k] = std::max(out.farthest_visible_m[k], part.farthest[k]);
    }
  }
  if (parts.size() == 1 && channels_.size() == 1) {
    std::swap(out.channels[0].raster, parts[0].lights);  // the common case: no copy
  } else {
    for (const Part& part : parts) {
      for (const ScheduledLight& l : part.lights) out.channels[l.channel].raster.push_back(l);
    }
  }
  if (w.coalesce) {
    // The lights were evaluated below the cull; their groups decide, and the counts follow.
    out.counts.visible = 0;
    out.farthest_visible_m.fill(0.0);
    for (std::size_t c = 0; c < channels_.size(); ++c) {
      coalesce_lights(out.channels[c].raster, channels_[c], w.f.coalesce_rad,
                      static_cast<float>(options_.cull_visibility_ratio), out);
    }
  }
}

LightpointScheduler::Frame LightpointScheduler::begin_frame(const FrameConditions& f,
                                                            double radius) const {
  Frame w(f);
  w.coalesce = f.coalesce_rad > 0.0;
  for (const LightDefinition& ld : definitions_) w.defs.push_back(definition_frame(ld, f));
  for (const Channel& c : channels_) {
    w.chans.push_back(channel_frame(f.eye, c));
    w.half_width.push_back(0.5f * static_cast<float>(c.width_px));
    w.half_height.push_back(0.5f * static_cast<float>(c.height_px));
  }
  w.runs = runs_in_reach(f.eye, radius);
  w.kf = kernel_frame(f, options_.cull_visibility_ratio * (w.coalesce ? kCoalesceFloor : 1.0));
  w.kernel = kernel_for(static_cast<int>(w.chans.size()), f.fog.has_value());
  // With one thread and one channel the calligraphic candidates are gathered as the lights are
  // made, saving a pass over the list.
  w.gather_candidates = channels_.size() == 1 && channels_[0].calligraphic && !w.coalesce;
  return w;
}

void LightpointScheduler::schedule_into(const FrameConditions& f, FrameSchedule& out) const {
  check_frame(f);  // stage 0
  out.channels.resize(channels_.size());
  for (ChannelLights& c : out.channels) {
    c.raster.clear(), c.calligraphic.clear();
    c.shed_to_raster = 0, c.calligraphic_estimated_s = 0.0;
  }
  out.counts = FrameCounts{};
  out.farthest_visible_m.fill(0.0);
  out.counts.lights_total = static_cast<int>(id_.size());
  out.cull_radius_m = cull_radius_m(f);
  const Frame w = begin_frame(f, out.cull_radius_m);  // stage 1

  // Stage 2, the runs in parts, one per thread. The first part reuses the previous frame's list
  // memory; candidates are kept per thread from frame to frame, so a frame loop does not
  // allocate.
  const int threads = std::max(1, std::min<int>(options_.threads, static_cast<int>(w.runs.size())));
  const std::vector<std::size_t> first = part_bounds(w.runs, threads);
  std::vector<Part> parts(threads);
  thread_local std::vector<ScheduleCandidate> candidates;
  parts[0].lights.swap(out.channels[0].raster);
  parts[0].lights.clear();
  parts[0].candidates.swap(candidates);
  parts[0].candidates.clear();
  const auto work = [&](int p) {
    Block block;
    for (std::size_t r = first[p]; r < first[p + 1]; ++r)
      evaluate_run(w, w.runs[r], block, parts[p]);
  };
  if (threads == 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (int p = 0; p < threads; ++p) pool.emplace_back(work, p);
    for (std::thread& t : pool) t.join();
  }
  join_parts(w, parts, out);  // stage 3

  // Stage 4, each channel's budget: the chosen calligraphic lights move out of its raster list.
  for (std::size_t c = 0; c < channels_.size(); ++c) {
    ChannelLights& lists = out.channels[c];
    candidates.clear();
    if (w.gather_candidates && parts.size() == 1) {
      candidates.swap(parts[0].candidates);
    } else if (channels_[c].calligraphic) {
      for (std::size_t i = 0; i < lists.raster.size(); ++i) {
        const std::uint32_t d = lists.raster[i].definition;
        if (calligraphic_allowed_[d]) {
          candidates.push_back({significance_[d], lists.raster[i].visibility_ratio,
                                lists.raster[i].id, static_cast<std::uint32_t>(i)});
        }
      }
    }
    choose_calligraphic(lists, candidates, channels_[c].calligraphic_budget_s,
                        options_.calligraphic_point_cost_s);
    out.counts.raster += static_cast<int>(lists.raster.size());
    out.counts.calligraphic += static_cast<int>(lists.calligraphic.size());
    out.counts.shed_to_raster += lists.shed_to_raster;
  }
  out.counts.culled = out.counts.lights_total - out.counts.raster - out.counts.calligraphic;
}

}  // namespace caligo
