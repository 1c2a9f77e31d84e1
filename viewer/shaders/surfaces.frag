// caligo raster path on the GPU, pass 1: surfaces and fog, then the display's tone map and toe.
// The GLSL form of raster/src/surfaces.cpp (SurfaceRenderer) and raster/src/renderer.cpp
// (scene_to_display); the CPU path is the reference and tests/viewer holds the two equal.
//
// Per pixel, n × n rays on a regular grid through the image plane at unit distance; a ray that
// meets the ground at distance t (in units of its direction's length) shows a Lambertian
// surface, L0 = ρ E / π, through Koschmieder's fog with airlight, L = L0 e^(-σ t |d|) +
// L_h (1 - e^(-σ t |d|)); one that does not, the horizon luminance L_h. The pixel is the
// rays' mean (scene-referred cd/m²); the display frame is toe(s L, black) = √((s L)² + b²),
// s the illuminance tone map's scale T_E(E) / E for this frame.
//
// Runway markings: the FAA precision-runway pattern (AC 150/5340-1M) with the dimensions of
// raster/src/surfaces.cpp, each landing end painting its half of the runway.
//
// Precision: where the GL has double precision (GL_ARB_gpu_shader_fp64, core in OpenGL 4.0) the
// rays, the ground and the markings are shaded in double, the CPU's own operations in its order
// (and `precise`, so no fused multiply-add), and only the fog's exponential is single precision;
// on a bare 3.3 GL everything is single precision (marking edges may then fall a pixel apart
// where a ray lands within a millimetre of one, docs/viewer.md).
//
// Output: the display luminance (cd/m²) into a single-channel 32-bit float target, the rows
// bottom-up as OpenGL counts them (row y from the top is gl_FragCoord.y = H - 1 - y).
#version 330 core
#ifdef GL_ARB_gpu_shader5
#extension GL_ARB_gpu_shader5 : enable
#define EXACT precise
#else
#define EXACT
#endif
#ifdef GL_ARB_gpu_shader_fp64
#extension GL_ARB_gpu_shader_fp64 : enable
#define REAL double
#define REAL2 dvec2
#define REAL3 dvec3
#define REAL4 dvec4
#define L(x) x##lf
#else
#define REAL float
#define REAL2 vec2
#define REAL3 vec3
#define REAL4 vec4
#define L(x) x
#endif

const int kMaxHalves = 16;

uniform ivec2 u_size;                   // pixels
uniform REAL2 u_tan_half;               // tan(horizontal fov / 2), tan(vertical fov / 2)
uniform REAL3 u_forward, u_right, u_up;  // the channel's view basis (east, north, up)
uniform REAL3 u_eye;                    // east, north (metres) and height above the ground plane
uniform int u_samples;                  // rays per axis per pixel
uniform REAL u_ambient_lx, u_horizon_cd_m2, u_sigma_per_m;  // scene-referred
uniform float u_scale;                  // s = T_E(E) / E
uniform float u_black2;                 // black² (cd/m²)²
uniform REAL3 u_reflectance;            // ground, runway, marking
uniform int u_halves;
uniform REAL2 u_threshold[kMaxHalves];  // threshold (east, north), metres
uniform REAL4 u_axes[kMaxHalves];       // along (east, north), across (east, north)
uniform REAL2 u_extent[kMaxHalves];     // length, width (metres)
uniform ivec4 u_designation[kMaxHalves];  // letter glyph (-1 none), digits, digit 0, digit 1
uniform int u_glyphs[65];               // 13 glyphs × 5 rows, 3 bits a row (runway_glyph_rows)

out float display_cd_m2;

// FAA AC 150/5340-1M precision-runway markings, metres: raster/src/surfaces.cpp's.
const REAL kThresholdSetback = L(6.1);
const REAL kThresholdStripeLong = L(45.7);
const REAL kThresholdStripeWide = L(1.75);
const REAL kDesignationGap = L(12.2);
const REAL kGlyphLong = L(18.3);
const REAL kGlyphWide = L(6.1);
const REAL kGlyphSpacing = L(4.6);
const REAL kCentrelineStripe = L(36.6);
const REAL kCentrelineGap = L(24.4);
const REAL kCentrelineWide = L(0.91);
const REAL kSideStripeWide = L(0.91);
const REAL kAimingPointStart = L(304.8);
const REAL kAimingPointLong = L(45.7);
const REAL kAimingPointWide = L(9.1);
const REAL kMarkingInnerEdge = L(11.0);
const REAL kTouchdownBarLong = L(22.9);
const REAL kTouchdownBarWide = L(1.83);
const REAL kTouchdownBarSpacing = L(1.52);
const REAL kPi = L(3.14159265358979323846);

bool within(REAL v, REAL lo, REAL hi) { return v >= lo && v < hi; }

int threshold_stripes_per_side(REAL width_m) {
  if (width_m < L(20.6)) return 2;
  if (width_m < L(26.7)) return 3;
  if (width_m < L(38.0)) return 4;
  if (width_m < L(53.0)) return 6;
  return 8;
}

bool glyph_covers(int g, REAL a, REAL c) {
  if (a < L(0.0) || a >= kGlyphLong || c < L(0.0) || c >= kGlyphWide) return false;
  int row = 4 - min(4, int(a / (kGlyphLong / L(5.0))));
  int col = min(2, int(c / (kGlyphWide / L(3.0))));
  return ((u_glyphs[g * 5 + row] >> (2 - col)) & 1) != 0;
}

// A row of `count` glyphs (g0, g1) centred on the centreline, starting `start` from the threshold.
bool row_covers(int count, int g0, int g1, REAL start, REAL a, REAL c) {
  if (count <= 0 || !within(a, start, start + kGlyphLong)) return false;
  EXACT REAL n = REAL(count);
  EXACT REAL total = n * kGlyphWide + (n - L(1.0)) * kGlyphSpacing;
  EXACT REAL left = -total / L(2.0);
  if (glyph_covers(g0, a - start, c - left)) return true;
  left += kGlyphWide + kGlyphSpacing;
  return count > 1 && glyph_covers(g1, a - start, c - left);
}

REAL marking_or_runway(int k, REAL a, REAL c) {
  REAL paint = u_reflectance.z, plain = u_reflectance.y;
  REAL width = u_extent[k].y;
  EXACT REAL half_w = width / L(2.0);
  EXACT REAL ac = abs(c);
  if (ac >= half_w - kSideStripeWide) return paint;
  if (within(a, kThresholdSetback, kThresholdSetback + kThresholdStripeLong)) {
    int per_side = threshold_stripes_per_side(width);
    EXACT REAL x = ac - kThresholdStripeWide;
    if (x >= L(0.0) && x < REAL(per_side) * L(2.0) * kThresholdStripeWide &&
        mod(x, L(2.0) * kThresholdStripeWide) < kThresholdStripeWide) {
      return paint;
    }
    return plain;
  }
  ivec4 d = u_designation[k];
  EXACT REAL row_start = kThresholdSetback + kThresholdStripeLong + kDesignationGap;
  if (d.x >= 0) {
    if (row_covers(1, d.x, 0, row_start, a, c)) return paint;
    row_start += kGlyphLong + kDesignationGap;
  }
  if (row_covers(d.y, d.z, d.w, row_start, a, c)) return paint;
  EXACT REAL designation_end = row_start + (d.y == 0 ? L(0.0) : kGlyphLong);
  if (within(ac, kMarkingInnerEdge, kMarkingInnerEdge + kAimingPointWide) &&
      within(a, kAimingPointStart, kAimingPointStart + kAimingPointLong)) {
    return paint;
  }
  const REAL kGroupStart[5] = REAL[5](L(152.4), L(457.2), L(609.6), L(762.0), L(914.4));
  const int kGroupBars[5] = int[5](3, 2, 2, 1, 1);
  for (int g = 0; g < 5; ++g) {
    if (!within(a, kGroupStart[g], kGroupStart[g] + kTouchdownBarLong)) continue;
    EXACT REAL x = ac - kMarkingInnerEdge;
    EXACT REAL pitch = kTouchdownBarWide + kTouchdownBarSpacing;
    if (x >= L(0.0) && x < REAL(kGroupBars[g]) * pitch && mod(x, pitch) < kTouchdownBarWide) {
      return paint;
    }
  }
  EXACT REAL cl_start = designation_end + kDesignationGap;
  if (ac < kCentrelineWide / L(2.0) && a >= cl_start &&
      mod(a - cl_start, kCentrelineStripe + kCentrelineGap) < kCentrelineStripe) {
    return paint;
  }
  return plain;
}

// The scene-referred luminance along direction d.
REAL shade(REAL3 d) {
  REAL height = u_eye.z;
  if (!(d.z < L(0.0) && height > L(0.0))) return u_horizon_cd_m2;
  EXACT REAL len = sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
  EXACT REAL t = height / -d.z;
  EXACT REAL ge = u_eye.x + t * d.x;
  EXACT REAL gn = u_eye.y + t * d.y;
  REAL rho = u_reflectance.x;
  for (int k = 0; k < u_halves; ++k) {
    EXACT REAL de = ge - u_threshold[k].x;
    EXACT REAL dn = gn - u_threshold[k].y;
    REAL4 ax = u_axes[k];
    EXACT REAL a = de * ax.x + dn * ax.y;
    EXACT REAL c = de * ax.z + dn * ax.w;
    if (a >= L(0.0) && a < u_extent[k].x / L(2.0) && abs(c) < u_extent[k].y / L(2.0)) {
      rho = marking_or_runway(k, a, c);
      break;
    }
  }
  EXACT REAL l0 = rho * u_ambient_lx / kPi;
  EXACT REAL z = -u_sigma_per_m * t * len;
  EXACT REAL tr = REAL(exp(float(max(z, L(-700.0)))));
  EXACT REAL l = l0 * tr + u_horizon_cd_m2 * (L(1.0) - tr);
  return l;
}

void main() {
  int x = int(gl_FragCoord.x);
  int y = u_size.y - 1 - int(gl_FragCoord.y);  // rows from the top, as the CPU counts them
  EXACT REAL inv_n = L(1.0) / REAL(u_samples);
  EXACT REAL acc = L(0.0);
  for (int sy = 0; sy < u_samples; ++sy) {
    EXACT REAL v = (L(1.0) - L(2.0) * (REAL(y) + (REAL(sy) + L(0.5)) * inv_n) / REAL(u_size.y)) *
                   u_tan_half.y;
    for (int sx = 0; sx < u_samples; ++sx) {
      EXACT REAL u = (L(-1.0) + L(2.0) * (REAL(x) + (REAL(sx) + L(0.5)) * inv_n) /
                      REAL(u_size.x)) * u_tan_half.x;
      EXACT REAL3 d = u_forward + u * u_right + v * u_up;
      acc += shade(d);
    }
  }
  EXACT float scene = float(acc * (L(1.0) / REAL(u_samples * u_samples)));
  EXACT float l = u_scale * scene;
  display_cd_m2 = sqrt(l * l + u_black2);
}
