#include "caligo/raster/surfaces.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>

namespace caligo::raster {
namespace {

constexpr double kDeg = kPi / 180.0;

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
    h.east_m = e.threshold_east_m, h.north_m = e.threshold_north_m;
    const double hd = e.heading_deg * kDeg;
    h.along[0] = std::sin(hd), h.along[1] = std::cos(hd);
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
  for (const RunwayHalf& h : halves_) {
    const double de = east_m - h.east_m, dn = north_m - h.north_m;
    const double a = de * h.along[0] + dn * h.along[1];
    if (!(a >= 0.0 && a < h.length_m / 2.0)) continue;
    const double c = de * h.across[0] + dn * h.across[1];
    if (std::fabs(c) >= h.width_m / 2.0) continue;
    return marking_or_runway(h, a, c);
  }
  return materials_.ground;
}

CandelaPerM2 SurfaceRenderer::luminance(const EyePoint& eye, const double dir[3],
                                        const SurfaceLighting& lit) const {
  const double len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
  double t_hit = std::numeric_limits<double>::infinity();
  double rho = 0.0, shade = 0.0;  // reflectance, and the share of E on the surface hit
  const double height = eye.up_m - ground_up_m_;
  if (dir[2] < 0.0 && height > 0.0) {
    t_hit = height / -dir[2];
    rho = ground_reflectance(eye.east_m + t_hit * dir[0], eye.north_m + t_hit * dir[1]);
    shade = 1.0;
  }
  for (const VerificationTarget& tg : targets_) {
    const double f = tg.facing_deg * kDeg;
    const double n[2] = {std::sin(f), std::cos(f)};
    const double denom = dir[0] * n[0] + dir[1] * n[1];
    if (denom == 0.0) continue;
    const double t = ((tg.east_m - eye.east_m) * n[0] + (tg.north_m - eye.north_m) * n[1]) / denom;
    if (!(t > 0.0) || t >= t_hit) continue;
    const double pe = eye.east_m + t * dir[0] - tg.east_m,
                 pn = eye.north_m + t * dir[1] - tg.north_m;
    const double lateral = pe * n[1] - pn * n[0];
    const double up = eye.up_m + t * dir[2] - ground_up_m_;
    if (std::fabs(lateral) <= tg.width_m / 2.0 && up >= 0.0 && up <= tg.height_m) {
      t_hit = t, rho = tg.reflectance, shade = 0.5;
    }
  }
  const double lh = lit.horizon.value();
  if (!std::isfinite(t_hit)) return CandelaPerM2(lh);
  const double l0 = rho * shade * lit.ambient.value() / kPi;
  const double tr = std::exp(-lit.sigma.value() * t_hit * len);
  return CandelaPerM2(l0 * tr + lh * (1.0 - tr));
}

float SurfaceRenderer::pixel(const ImagePlane& plane, const ViewBasis& view, const EyePoint& eye,
                             const SurfaceLighting& lighting, int x, int y, int samples) const {
  const int w = plane.width_px, h = plane.height_px;
  const double th = plane.tan_half_horizontal, tv = plane.tan_half_vertical;
  const double inv_n = 1.0 / samples, inv_count = 1.0 / (samples * samples);
  double sum = 0.0;
  for (int sy = 0; sy < samples; ++sy) {
    const double v = (1.0 - 2.0 * (y + (sy + 0.5) * inv_n) / h) * tv;
    for (int sx = 0; sx < samples; ++sx) {
      const double u = (-1.0 + 2.0 * (x + (sx + 0.5) * inv_n) / w) * th;
      const double dir[3] = {view.forward[0] + u * view.right[0] + v * view.up[0],
                             view.forward[1] + u * view.right[1] + v * view.up[1],
                             view.forward[2] + u * view.right[2] + v * view.up[2]};
      sum += luminance(eye, dir, lighting).value();
    }
  }
  return static_cast<float>(sum * inv_count);
}

void SurfaceRenderer::render(HdrFrame& frame, const ViewBasis& view, const EyePoint& eye,
                             const SurfaceLighting& lighting, int samples) const {
  lighting.validate();
  if (samples < 1 || samples > 8) {
    throw std::invalid_argument("surfaces: samples per axis must lie in 1..8");
  }
  const ImagePlane plane = frame.plane();
  for (int y = 0; y < frame.height(); ++y) {
    for (int x = 0; x < frame.width(); ++x) {
      frame.at(x, y) = pixel(plane, view, eye, lighting, x, y, samples);
    }
  }
}

}  // namespace caligo::raster
