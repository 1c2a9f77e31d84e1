#include "caligo/raster/surfaces.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>

namespace caligo::raster {
namespace {

// FAA AC 150/5340-1M precision-runway markings, metres (the feet they come from in
// docs/surfaces.md).
constexpr double kThresholdSetback = 6.1;      // 20 ft from the threshold to the stripes
constexpr double kThresholdStripeLong = 45.7;  // 150 ft
constexpr double kThresholdStripeWide = 1.75;  // 5.75 ft, and as much between stripes
constexpr double kDesignationGap = 12.2;       // 40 ft before and after the designation
constexpr double kGlyphLong = 18.3;            // 60 ft
constexpr double kGlyphWide = 6.1;             // 20 ft
constexpr double kGlyphSpacing = 4.6;          // 15 ft between the glyphs of a number
constexpr double kCentrelineStripe = 36.6;     // 120 ft
constexpr double kCentrelineGap = 24.4;        // 80 ft
constexpr double kCentrelineWide = 0.91;       // 36 in (precision runways)
constexpr double kSideStripeWide = 0.91;       // 3 ft
constexpr double kAimingPointStart = 304.8;    // 1000 ft
constexpr double kAimingPointLong = 45.7;      // 150 ft
constexpr double kAimingPointWide = 9.1;       // 30 ft
constexpr double kMarkingInnerEdge = 11.0;     // 36 ft from the centreline
constexpr double kTouchdownBarLong = 22.9;     // 75 ft
constexpr double kTouchdownBarWide = 1.83;     // 6 ft
constexpr double kTouchdownBarSpacing = 1.52;  // 5 ft

// Touchdown-zone bar groups: distance from the threshold (500, 1500, 2000, 2500, 3000 ft) and bars
// per side.
constexpr std::array<std::pair<double, int>, 5> kTouchdownGroups{
    {{152.4, 3}, {457.2, 2}, {609.6, 2}, {762.0, 1}, {914.4, 1}}};

// Threshold stripes per side by runway width (60, 75, 100, 150, 200 ft: 4, 6, 8, 12, 16 stripes).
int threshold_stripes_per_side(double width_m) {
  if (width_m < 20.6) return 2;
  if (width_m < 26.7) return 3;
  if (width_m < 38.0) return 4;
  if (width_m < 53.0) return 6;
  return 8;
}

// 3 × 5 block glyphs, top row first, bit 2 the left column: 0-9, then L, C, R.
constexpr std::array<std::array<std::uint8_t, 5>, 13> kGlyphs{{
    {7, 5, 5, 5, 7},  // 0
    {2, 6, 2, 2, 7},  // 1
    {7, 1, 7, 4, 7},  // 2
    {7, 1, 7, 1, 7},  // 3
    {5, 5, 7, 1, 1},  // 4
    {7, 4, 7, 1, 7},  // 5
    {7, 4, 7, 5, 7},  // 6
    {7, 1, 1, 1, 1},  // 7
    {7, 5, 7, 5, 7},  // 8
    {7, 5, 7, 1, 7},  // 9
    {4, 4, 4, 4, 7},  // L
    {7, 4, 4, 4, 7},  // C
    {6, 5, 6, 5, 5},  // R
}};
constexpr int kGlyphL = 10, kGlyphC = 11, kGlyphR = 12;

// Glyph `g` covers local (a, c): a from its near edge toward the far end (the glyph's top is
// farthest from the threshold, so it reads upright from the approach), c from its left edge.
bool glyph_covers(int g, double a, double c) {
  if (a < 0.0 || a >= kGlyphLong || c < 0.0 || c >= kGlyphWide) return false;
  const int row = 4 - std::min(4, static_cast<int>(a / (kGlyphLong / 5.0)));
  const int col = std::min(2, static_cast<int>(c / (kGlyphWide / 3.0)));
  return (kGlyphs[g][row] >> (2 - col)) & 1;
}

bool in(double v, double lo, double hi) {
  return v >= lo && v < hi;
}

void check_unit(double v, const char* name) {
  if (!std::isfinite(v) || v < 0.0 || v > 1.0) {
    throw std::invalid_argument(std::string("surfaces: ") + name + " reflectance must lie in 0..1");
  }
}

}  // namespace

std::span<const std::uint8_t, 65> runway_glyph_rows() {
  static_assert(sizeof(kGlyphs) == 65, "the glyph rows are one contiguous table");
  return std::span<const std::uint8_t, 65>(kGlyphs.front().data(), 65);
}

void SurfaceMaterials::validate() const {
  check_unit(ground, "ground");
  check_unit(runway, "runway");
  check_unit(marking, "marking");
}

void SurfaceLighting::validate() const {
  const auto ok = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!ok(ambient.value()) || !ok(horizon.value()) || !ok(sigma.value())) {
    throw std::invalid_argument(
        "surfaces: ambient illuminance, horizon luminance and extinction must be finite and >= 0");
  }
  if (fog) {
    fog->validate();
    if (!std::isfinite(fog_ground_up_m)) {
      throw std::invalid_argument("surfaces: the fog's ground height must be finite");
    }
  }
}

SurfaceRenderer::SurfaceRenderer(const Scene& scene, SurfaceMaterials materials,
                                 std::vector<VerificationTarget> targets)
    : materials_(materials), targets_(std::move(targets)) {
  materials_.validate();
  for (const VerificationTarget& t : targets_) {
    if (!std::isfinite(t.east_m) || !std::isfinite(t.north_m) || !std::isfinite(t.facing_deg) ||
        !(t.width_m > 0.0) || !(t.height_m > 0.0) || !std::isfinite(t.width_m) ||
        !std::isfinite(t.height_m)) {
      throw std::invalid_argument("surfaces: a target needs a finite position and a size > 0");
    }
    check_unit(t.reflectance, "target");
  }
  if (!scene.runway_ends.empty()) ground_up_m_ = scene.runway_ends.front().elevation_m;
  for (const RunwayEnd& e : scene.runway_ends) {
    RunwayHalf h;
    const double hd = e.heading_deg * kDeg;
    h.along[0] = std::sin(hd), h.along[1] = std::cos(hd);
    // The pavement starts at the runway's physical end, a displaced threshold's distance behind
    // the threshold (its markings are drawn there: displaced-threshold arrows are not).
    h.east_m = e.threshold_east_m - e.displaced_threshold_m * h.along[0];
    h.north_m = e.threshold_north_m - e.displaced_threshold_m * h.along[1];
    h.across[0] = std::cos(hd), h.across[1] = -std::sin(hd);
    h.length_m = e.length.value(), h.width_m = e.width.value();
    for (const char ch : e.designator) {
      if (ch >= '0' && ch <= '9') h.number.push_back(ch - '0');
      if (ch == 'L') h.letter = kGlyphL;
      if (ch == 'C') h.letter = kGlyphC;
      if (ch == 'R') h.letter = kGlyphR;
    }
    halves_.push_back(std::move(h));
  }
}

double SurfaceRenderer::marking_or_runway(const RunwayHalf& h, double a, double c) const {
  const double paint = materials_.marking, plain = materials_.runway;
  const double half_w = h.width_m / 2.0, ac = std::fabs(c);
  // Side stripes along the edges.
  if (ac >= half_w - kSideStripeWide) return paint;
  // Threshold stripes, symmetric about the centreline with a double gap there.
  if (in(a, kThresholdSetback, kThresholdSetback + kThresholdStripeLong)) {
    const int per_side = threshold_stripes_per_side(h.width_m);
    const double x = ac - kThresholdStripeWide;  // from the first stripe's inner edge
    if (x >= 0.0 && x < per_side * 2.0 * kThresholdStripeWide &&
        std::fmod(x, 2.0 * kThresholdStripeWide) < kThresholdStripeWide) {
      return paint;
    }
    return plain;
  }
  // Designation: the side letter (if any, painted nearer the threshold: it reads below the
  // number) then the number, each a row of glyphs centred on the centreline.
  double row_start = kThresholdSetback + kThresholdStripeLong + kDesignationGap;
  const auto row_covers = [&](std::span<const int> glyphs, double start) {
    if (glyphs.empty() || !in(a, start, start + kGlyphLong)) return false;
    const auto n = static_cast<double>(glyphs.size());
    const double total = n * kGlyphWide + (n - 1.0) * kGlyphSpacing;
    double left = -total / 2.0;
    for (int g : glyphs) {
      if (glyph_covers(g, a - start, c - left)) return true;
      left += kGlyphWide + kGlyphSpacing;
    }
    return false;
  };
  if (h.letter >= 0) {
    if (row_covers(std::span<const int>(&h.letter, 1), row_start)) return paint;
    row_start += kGlyphLong + kDesignationGap;
  }
  if (row_covers(h.number, row_start)) return paint;
  const double designation_end = row_start + (h.number.empty() ? 0.0 : kGlyphLong);
  // Aiming point and touchdown-zone bars, outside the centreline band.
  if (in(ac, kMarkingInnerEdge, kMarkingInnerEdge + kAimingPointWide) &&
      in(a, kAimingPointStart, kAimingPointStart + kAimingPointLong)) {
    return paint;
  }
  for (const auto& [start, bars] : kTouchdownGroups) {
    if (!in(a, start, start + kTouchdownBarLong)) continue;
    const double x = ac - kMarkingInnerEdge;
    const double pitch = kTouchdownBarWide + kTouchdownBarSpacing;
    if (x >= 0.0 && x < bars * pitch && std::fmod(x, pitch) < kTouchdownBarWide) return paint;
  }
  // Centreline stripes from after the designation.
  const double cl_start = designation_end + kDesignationGap;
  if (ac < kCentrelineWide / 2.0 && a >= cl_start &&
      std::fmod(a - cl_start, kCentrelineStripe + kCentrelineGap) < kCentrelineStripe) {
    return paint;
  }
  return plain;
}

double SurfaceRenderer::ground_reflectance(double east_m, double north_m) const {
  // The same as a ground ray's reflectance in shade_rays (the same expressions, the same bits).
  for (const RunwayHalf& h : halves_) {
    const double de = east_m - h.east_m, dn = north_m - h.north_m;
    const double a = de * h.along[0] + dn * h.along[1];
    const double c = de * h.across[0] + dn * h.across[1];
    if (a >= 0.0 && a < h.length_m / 2.0 && std::fabs(c) < h.width_m / 2.0) {
      return marking_or_runway(h, a, c);
    }
  }
  return materials_.ground;
}

namespace {

// e^z for z <= 0 (clamped at -700, where e^z < 1e-304 is nothing next to the airlight): z = k ln2 +
// r with |r| <= ln2 / 2, k rounded to nearest by the 1.5 * 2^52 shift and ln2 split so that k ln2
// is exact (fdlibm's ln2_hi / ln2_lo); e^r by its Taylor series to r^12 (relative error below
// 1e-14); 2^k built in the exponent bits. Branch-free, so that a row of rays vectorises, and the
// same bits for one ray alone or in a row.
inline double exp_nonpositive(double z) {
  z = z < -700.0 ? -700.0 : z;
  constexpr double kShift = 0x1.8p52;
  const double kd = z * 1.4426950408889634074 + kShift;
  const double k = kd - kShift;
  const double r = (z - k * 6.93147180369123816490e-01) - k * 1.90821492927058770002e-10;
  double p = 1.0 / 479001600.0;  // 1/12!
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  // kd's low mantissa bits hold k (two's complement): k + 1023 in the exponent field.
  const std::uint64_t bits = (std::bit_cast<std::uint64_t>(kd) + 1023u) << 52;
  return p * std::bit_cast<double>(bits);
}

}  // namespace

// A run of rays, each shaded in closed form (the header's formulas) in three passes over the
// run: the rays and where they meet the ground (branch-free, vectorised), what they meet there
// (runway, marking, ground, target: branchy, one ray at a time), the fog (branch-free). A ray's
// result depends on its own direction alone, so the same ray gives the same bits in any run.
struct SurfaceRenderer::Rays {
  std::vector<double> dx, dy, dz, len, t, rho, shade, out, acc, ge, gn;
  // The image-plane u of every ray of a row (the same for every row), for the run it was made for.
  std::vector<double> u;
  int u_x0 = -1, u_count = -1, u_samples = -1, u_width = -1;
  double u_tan = 0.0;
  std::vector<std::int8_t> half;  // the runway half a ground ray meets, -1 none
  void resize(std::size_t n) {
    for (auto* v : {&dx, &dy, &dz, &len, &t, &rho, &shade, &out, &ge, &gn}) v->resize(n);
    half.resize(n);
  }
};

// Cloned for AVX-512 and AVX2 (chosen at load time by the CPU): wider vectors, the same IEEE
// operations (no FMA), so the same bits on every machine.
[[gnu::target_clones("avx512f", "avx2", "default")]] void SurfaceRenderer::shade_rays(
    const EyePoint& eye, const SurfaceLighting& lit, Rays& r, std::size_t n) const {
  const double height = eye.up_m - ground_up_m_;
  const double inf = std::numeric_limits<double>::infinity();
  double* __restrict t = r.t.data();  // (t, len, ...: the rays' own arrays, never aliased)
  double* __restrict len = r.len.data();
  const double* __restrict dx = r.dx.data();
  const double* __restrict dy = r.dy.data();
  const double* __restrict dz = r.dz.data();
  for (std::size_t i = 0; i < n; ++i) {
    len[i] = std::sqrt(dx[i] * dx[i] + dy[i] * dy[i] + dz[i] * dz[i]);
    const double hit = height / -dz[i];
    t[i] = ((dz[i] < 0.0) & (height > 0.0)) ? hit : inf;
  }
  // What the ground rays meet: ground_reflectance's tests for every runway half, branch-free
  // (the first half that holds the point wins, as there), then the markings of the points on a
  // runway, one at a time.
  double* __restrict rho = r.rho.data();
  double* __restrict shade = r.shade.data();
  double* __restrict ge = r.ge.data();
  double* __restrict gn = r.gn.data();
  std::int8_t* __restrict half = r.half.data();
  const double ground = materials_.ground;
  const double eye_e = eye.east_m, eye_n = eye.north_m;  // locals: no aliasing with the rows
  for (std::size_t i = 0; i < n; ++i) {
    const bool hit = t[i] != inf;
    ge[i] = eye_e + t[i] * dx[i];
    gn[i] = eye_n + t[i] * dy[i];
    rho[i] = hit ? ground : 0.0;
    shade[i] = hit ? 1.0 : 0.0;
  }
  std::fill(half, half + n, std::int8_t{-1});
  for (std::size_t k = halves_.size(); k-- > 0;) {
    const RunwayHalf& h = halves_[k];
    const double half_length = h.length_m / 2.0, half_width = h.width_m / 2.0;
    const double he = h.east_m, hn = h.north_m, al0 = h.along[0], al1 = h.along[1],
                 ac0 = h.across[0], ac1 = h.across[1];
    const auto mark = static_cast<std::int8_t>(k);
    for (std::size_t i = 0; i < n; ++i) {
      const double de = ge[i] - he, dn = gn[i] - hn;
      const double a = de * al0 + dn * al1;
      const double c = de * ac0 + dn * ac1;
      const bool on = (t[i] != inf) & (a >= 0.0) & (a < half_length) & (std::fabs(c) < half_width);
      half[i] = on ? mark : half[i];
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (half[i] < 0) continue;
    const RunwayHalf& h = halves_[static_cast<std::size_t>(half[i])];
    const double de = ge[i] - h.east_m, dn = gn[i] - h.north_m;
    rho[i] = marking_or_runway(h, de * h.along[0] + dn * h.along[1],
                               de * h.across[0] + dn * h.across[1]);
  }
  for (const VerificationTarget& tg : targets_) {
    const double f = tg.facing_deg * kDeg;
    const double nv[2] = {std::sin(f), std::cos(f)};
    for (std::size_t i = 0; i < n; ++i) {
      const double denom = dx[i] * nv[0] + dy[i] * nv[1];
      if (denom == 0.0) continue;
      const double d =
          ((tg.east_m - eye.east_m) * nv[0] + (tg.north_m - eye.north_m) * nv[1]) / denom;
      if (!(d > 0.0) || d >= t[i]) continue;
      const double pe = eye.east_m + d * dx[i] - tg.east_m,
                   pn = eye.north_m + d * dy[i] - tg.north_m;
      const double lateral = pe * nv[1] - pn * nv[0];
      const double up = eye.up_m + d * dz[i] - ground_up_m_;
      if (std::fabs(lateral) <= tg.width_m / 2.0 && up >= 0.0 && up <= tg.height_m) {
        t[i] = d, rho[i] = tg.reflectance, shade[i] = 0.5;
      }
    }
  }
  const double lh = lit.horizon.value(), ambient = lit.ambient.value(), sigma = lit.sigma.value();
  double* __restrict out = r.out.data();
  if (lit.fog) {
    // Fog with height: each ray's optical depth from the eye to what it meets (its height
    // eye + t dz), in closed form.
    const FogProfile& fog = *lit.fog;
    const double eye_h = eye.up_m - lit.fog_ground_up_m;
    for (std::size_t i = 0; i < n; ++i) {
      if (t[i] == inf) {
        out[i] = lh;
        continue;
      }
      const double l0 = rho[i] * shade[i] * ambient / kPi;
      const double tau =
          fog.optical_depth(Metres(eye_h), Metres(eye_h + t[i] * dz[i]), Metres(t[i] * len[i]));
      const double tr = exp_nonpositive(-tau);
      out[i] = l0 * tr + lh * (1.0 - tr);
    }
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const bool sky = t[i] == inf;
    const double l0 = rho[i] * shade[i] * ambient / kPi;
    const double tr = exp_nonpositive(-sigma * (sky ? 0.0 : t[i]) * len[i]);
    const double l = l0 * tr + lh * (1.0 - tr);
    out[i] = sky ? lh : l;
  }
}

CandelaPerM2 SurfaceRenderer::luminance(const EyePoint& eye, const double dir[3],
                                        const SurfaceLighting& lit) const {
  Rays r;
  r.resize(1);
  r.dx[0] = dir[0], r.dy[0] = dir[1], r.dz[0] = dir[2];
  shade_rays(eye, lit, r, 1);
  return CandelaPerM2(r.out[0]);
}

void SurfaceRenderer::row(const ImagePlane& plane, const ViewBasis& view, const EyePoint& eye,
                          const SurfaceLighting& lighting, int y, int x0, int count, int samples,
                          Rays& rays, float* out) const {
  const int w = plane.width_px, h = plane.height_px;
  const double th = plane.tan_half_horizontal, tv = plane.tan_half_vertical;
  const double inv_n = 1.0 / samples, inv_count = 1.0 / (samples * samples);
  const auto ns = static_cast<std::size_t>(samples);
  const std::size_t n = static_cast<std::size_t>(count) * ns;
  rays.resize(n);
  rays.acc.assign(static_cast<std::size_t>(count), 0.0);
  double* __restrict acc = rays.acc.data();
  // Without roll the right vector is level: u * right_z adds nothing, so every ray of a sub-row
  // has the same dz, and a sub-row that does not look down meets nothing but sky (when there are
  // no targets standing in it): each of its rays is L_h, added as the rays would be.
  const bool level = view.right[2] == 0.0 && targets_.empty();
  const double height = eye.up_m - ground_up_m_;
  for (int sy = 0; sy < samples; ++sy) {
    const double v = (1.0 - 2.0 * (y + (sy + 0.5) * inv_n) / h) * tv;
    const double row_dz = view.forward[2] + 0.0 + v * view.up[2];
    if (level && !(row_dz < 0.0 && height > 0.0)) {
      const double lh = lighting.horizon.value();
      for (int x = 0; x < count; ++x) {
        for (int sx = 0; sx < samples; ++sx) acc[x] += lh;
      }
      continue;
    }
    if (rays.u_x0 != x0 || rays.u_count != count || rays.u_samples != samples ||
        rays.u_width != w || rays.u_tan != th) {
      rays.u.resize(n);
      for (int x = 0; x < count; ++x) {
        for (int sx = 0; sx < samples; ++sx) {
          rays.u[static_cast<std::size_t>(x) * ns + static_cast<std::size_t>(sx)] =
              (-1.0 + 2.0 * ((x0 + x) + (sx + 0.5) * inv_n) / w) * th;
        }
      }
      rays.u_x0 = x0, rays.u_count = count, rays.u_samples = samples, rays.u_width = w;
      rays.u_tan = th;
    }
    double* __restrict dx = rays.dx.data();
    double* __restrict dy = rays.dy.data();
    double* __restrict dz = rays.dz.data();
    const double* __restrict us = rays.u.data();
    const double* __restrict l = rays.out.data();
    const double f0 = view.forward[0], f1 = view.forward[1], f2 = view.forward[2];
    const double r0 = view.right[0], r1 = view.right[1], r2 = view.right[2];
    const double vu0 = v * view.up[0], vu1 = v * view.up[1], vu2 = v * view.up[2];
    for (std::size_t i = 0; i < n; ++i) {
      dx[i] = f0 + us[i] * r0 + vu0;
      dy[i] = f1 + us[i] * r1 + vu1;
      dz[i] = f2 + us[i] * r2 + vu2;
    }
    shade_rays(eye, lighting, rays, n);
    for (int x = 0; x < count; ++x) {
      for (int sx = 0; sx < samples; ++sx) {
        acc[x] += l[static_cast<std::size_t>(x) * ns + static_cast<std::size_t>(sx)];
      }
    }
  }
  for (int x = 0; x < count; ++x) {
    out[x] = static_cast<float>(acc[static_cast<std::size_t>(x)] * inv_count);
  }
}

void SurfaceRenderer::pixels(const ImagePlane& plane, const ViewBasis& view, const EyePoint& eye,
                             const SurfaceLighting& lighting, std::span<const PixelAt> at,
                             std::span<float> out, int samples) const {
  if (out.size() != at.size()) throw std::invalid_argument("surfaces: one output per pixel");
  Rays rays;  // one scratch for all of them: each a run of one pixel, as in its row
  for (std::size_t k = 0; k < at.size(); ++k) {
    row(plane, view, eye, lighting, at[k].y, at[k].x, 1, samples, rays, &out[k]);
  }
}

void SurfaceRenderer::render(HdrFrame& frame, const ViewBasis& view, const EyePoint& eye,
                             const SurfaceLighting& lighting, int samples) const {
  lighting.validate();
  if (samples < 1 || samples > 8) {
    throw std::invalid_argument("surfaces: samples per axis must lie in 1..8");
  }
  const ImagePlane plane = frame.plane();
  Rays rays;
  for (int y = 0; y < frame.height(); ++y) {
    row(plane, view, eye, lighting, y, 0, frame.width(), samples, rays, &frame.at(0, y));
  }
}

}  // namespace caligo::raster
