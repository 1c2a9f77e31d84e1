#include "caligo/emulator/verifier.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "caligo/core/scene.hpp"

namespace caligo::emulator {
namespace {

// A fit whose noise on a light is more than doubled by its neighbours does not resolve it.
constexpr double kMostVarianceInflation = 4.0;
// Beyond this many lights in one overlapping group the joint fit is not attempted.
constexpr std::size_t kLargestJointFit = 400;

// The fraction of a unit Gaussian (centre c, sigma s) over [a, b).
double gauss_mass(double a, double b, double c, double s) {
  const double k = 1.0 / (std::sqrt(2.0) * s);
  return 0.5 * (std::erfc((a - c) * k) - std::erfc((b - c) * k));
}

// A light's footprint on the frame: the box of its splat, and its normalised pixel weights
// (separable), zero outside the frame.
struct Footprint {
  int x0 = 0, y0 = 0, size = 1;
  std::vector<double> wx, wy;  // per column / row of the box; Σ over the full box = 1 each
  [[nodiscard]] double weight(int x, int y) const {
    const int i = x - x0, j = y - y0;
    if (i < 0 || j < 0 || i >= size || j >= size) return 0.0;
    return wx[static_cast<std::size_t>(i)] * wy[static_cast<std::size_t>(j)];
  }
};

Footprint footprint_of(const DrawnLight& l) {
  Footprint f;
  const int r = std::max(l.radius_px, 1);
  f.size = 2 * r + 1;
  f.x0 = static_cast<int>(std::floor(l.x_px)) - r;
  f.y0 = static_cast<int>(std::floor(l.y_px)) - r;
  f.wx.resize(static_cast<std::size_t>(f.size));
  f.wy.resize(static_cast<std::size_t>(f.size));
  const double s = std::max(l.sigma_px, 1e-3);
  double sx = 0.0, sy = 0.0;
  for (int i = 0; i < f.size; ++i) {
    f.wx[static_cast<std::size_t>(i)] = gauss_mass(f.x0 + i, f.x0 + i + 1, l.x_px, s);
    f.wy[static_cast<std::size_t>(i)] = gauss_mass(f.y0 + i, f.y0 + i + 1, l.y_px, s);
    sx += f.wx[static_cast<std::size_t>(i)];
    sy += f.wy[static_cast<std::size_t>(i)];
  }
  for (double& w : f.wx) w /= sx;
  for (double& w : f.wy) w /= sy;
  return f;
}

bool boxes_overlap(const Footprint& a, const Footprint& b) {
  return a.x0 < b.x0 + b.size && b.x0 < a.x0 + a.size && a.y0 < b.y0 + b.size &&
         b.y0 < a.y0 + a.size;
}

int find_root(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    parent[static_cast<std::size_t>(i)] =
        parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    i = parent[static_cast<std::size_t>(i)];
  }
  return i;
}

// L Lᵀ x = b for the Cholesky factor L in the lower triangle of a (row-major), in place.
void cholesky_solve(const std::vector<double>& a, std::size_t n, std::vector<double>& b) {
  for (std::size_t i = 0; i < n; ++i) {
    double v = b[i];
    for (std::size_t k = 0; k < i; ++k) v -= a[i * n + k] * b[k];
    b[i] = v / a[i * n + i];
  }
  for (std::size_t i = n; i-- > 0;) {
    double v = b[i];
    for (std::size_t k = i + 1; k < n; ++k) v -= a[k * n + i] * b[k];
    b[i] = v / a[i * n + i];
  }
}

// Cholesky of the symmetric positive (semi)definite n × n matrix a (row-major), in place, with
// `ridge` added to the diagonal; then the inverse's diagonal and the solution of a x = b.
bool solve_spd(std::vector<double>& a, std::size_t n, double ridge, std::vector<double>& b,
               std::vector<double>& inverse_diagonal) {
  for (std::size_t i = 0; i < n; ++i) a[i * n + i] += ridge;
  for (std::size_t j = 0; j < n; ++j) {
    double d = a[j * n + j];
    for (std::size_t k = 0; k < j; ++k) d -= a[j * n + k] * a[j * n + k];
    if (!(d > 0.0)) return false;
    d = std::sqrt(d);
    a[j * n + j] = d;
    for (std::size_t i = j + 1; i < n; ++i) {
      double v = a[i * n + j];
      for (std::size_t k = 0; k < j; ++k) v -= a[i * n + k] * a[j * n + k];
      a[i * n + j] = v / d;
    }
  }
  cholesky_solve(a, n, b);
  // diag(A⁻¹) = Σ_k (L⁻¹)_ki²: columns of L⁻¹ by forward substitution.
  inverse_diagonal.assign(n, 0.0);
  std::vector<double> e(n);
  for (std::size_t c = 0; c < n; ++c) {
    std::fill(e.begin(), e.end(), 0.0);
    for (std::size_t i = c; i < n; ++i) {
      double v = i == c ? 1.0 : 0.0;
      for (std::size_t k = c; k < i; ++k) v -= a[i * n + k] * e[k];
      e[i] = v / a[i * n + i];
      inverse_diagonal[c] += e[i] * e[i];
    }
  }
  return true;
}

// The spot of a light fitted alone: the centroid of the positive excess light (lit - dark) over
// a box of its footprint's size, first about the light's place in the scene, then about that
// centroid (a spot a little off its place pulls the first box's centroid towards it; the second
// box takes it whole), inside the frame.
void locate(const raster::HdrFrame& lit, const raster::HdrFrame& dark, const Footprint& f,
            const DrawnLight& l, LightMeasurement& m) {
  const bool known = std::isfinite(l.scene_x_px) && std::isfinite(l.scene_y_px);
  const double px = known ? l.scene_x_px : l.x_px, py = known ? l.scene_y_px : l.y_px;
  double cx = px, cy = py;
  const int half = f.size / 2;
  for (int pass = 0; pass < 2; ++pass) {
    const int x0 = std::max(static_cast<int>(std::floor(cx)) - half, 0);
    const int y0 = std::max(static_cast<int>(std::floor(cy)) - half, 0);
    const int x1 = std::min(static_cast<int>(std::floor(cx)) + half, lit.width() - 1);
    const int y1 = std::min(static_cast<int>(std::floor(cy)) + half, lit.height() - 1);
    double sum = 0.0, sx = 0.0, sy = 0.0;
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const double e = (static_cast<double>(lit.at(x, y)) - dark.at(x, y)) *
                         lit.pixel_solid_angle(x, y).value();
        if (!(e > 0.0)) continue;
        sum += e, sx += e * (x + 0.5), sy += e * (y + 0.5);
      }
    }
    if (!(sum > 0.0)) return;
    cx = sx / sum, cy = sy / sum;
  }
  m.located = true;
  m.located_x_px = cx, m.located_y_px = cy;
  m.position_error_px = std::hypot(cx - px, cy - py);
}

// Each drawn light's footprint on the display (an empty one for a light cut by the firmware);
// a light with no finite position or footprint is refused.
std::vector<Footprint> footprints_of(std::span<const DrawnLight> lights) {
  std::vector<Footprint> fp;
  fp.reserve(lights.size());
  for (const DrawnLight& l : lights) {
    if (l.cut) {  // not on the display: no footprint to fit
      fp.emplace_back();
      continue;
    }
    if (!std::isfinite(l.x_px) || !std::isfinite(l.y_px) || !std::isfinite(l.sigma_px) ||
        !(l.sigma_px > 0.0) || l.radius_px < 1 || l.radius_px > 256) {
      throw std::invalid_argument("verifier: light " + std::to_string(l.id) +
                                  " has no finite position or footprint");
    }
    fp.push_back(footprint_of(l));
  }
  return fp;
}

// Lights whose footprints' boxes overlap are fitted together: their groups (by a root light),
// found through a grid of 16-pixel cells. Cut lights are in none.
std::unordered_map<int, std::vector<std::size_t>> overlap_groups(std::span<const DrawnLight> lights,
                                                                 const std::vector<Footprint>& fp) {
  const std::size_t n = lights.size();
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  constexpr int kCell = 16;
  std::unordered_map<std::int64_t, std::vector<int>> cells;
  for (std::size_t i = 0; i < n; ++i) {
    if (lights[i].cut) continue;
    const Footprint& f = fp[i];
    for (int cy = f.y0 / kCell - 1; cy <= (f.y0 + f.size) / kCell; ++cy) {
      for (int cx = f.x0 / kCell - 1; cx <= (f.x0 + f.size) / kCell; ++cx) {
        std::vector<int>& in =
            cells[(static_cast<std::int64_t>(cy) << 32) ^ static_cast<std::uint32_t>(cx)];
        for (const int j : in) {
          if (boxes_overlap(f, fp[static_cast<std::size_t>(j)])) {
            parent[static_cast<std::size_t>(find_root(parent, static_cast<int>(i)))] =
                find_root(parent, j);
          }
        }
        in.push_back(static_cast<int>(i));
      }
    }
  }
  std::unordered_map<int, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < n; ++i) {
    if (!lights[i].cut) groups[find_root(parent, static_cast<int>(i))].push_back(i);
  }

  for (auto& [root, members] : groups) std::sort(members.begin(), members.end());
  return groups;
}

// The fits of every light, by index: its amplitude (and the X and Z ones, the same fit of the X
// and Z excess), its variance inflation, the share of its footprint inside the frame, the dark
// frame's luminance under it (weighted), its group and whether it was fitted alone.
struct Fits {
  explicit Fits(std::size_t n)
      : amplitude(n, 0.0),
        amplitude_x(n, 0.0),
        amplitude_z(n, 0.0),
        inflation(n, 1e30),
        inside(n, 0.0),
        background(n, 0.0),
        group(n, 0),
        alone(n, 0) {}
  std::vector<double> amplitude, amplitude_x, amplitude_z, inflation, inside, background;
  std::vector<int> group;
  std::vector<char> alone;
};

// One group's joint least-squares fit of its lights' amplitudes to the excess light (lit - dark)
// over the union of their boxes (or, for a group too large or too ill-conditioned, each alone).
void fit_group(const raster::HdrFrame& lit, const raster::HdrFrame& dark,
               const std::vector<Footprint>& fp, int root, const std::vector<std::size_t>& members,
               Fits& fits) {
  const int w = lit.width(), h = lit.height();
  const glm::dvec3 white = raster::chroma_white();
  const std::size_t g = members.size();
  // The group's pixels: the union of its boxes, inside the frame.
  int bx0 = w, by0 = h, bx1 = -1, by1 = -1;
  for (const std::size_t i : members) {
    bx0 = std::min(bx0, std::max(fp[i].x0, 0));
    by0 = std::min(by0, std::max(fp[i].y0, 0));
    bx1 = std::max(bx1, std::min(fp[i].x0 + fp[i].size, w) - 1);
    by1 = std::max(by1, std::min(fp[i].y0 + fp[i].size, h) - 1);
  }
  std::vector<double> gram(g * g, 0.0), rhs(g, 0.0), rhs_x(g, 0.0), rhs_z(g, 0.0), inv;
  for (int y = by0; y <= by1; ++y) {
    for (int x = bx0; x <= bx1; ++x) {
      double wsum = 0.0;
      for (const std::size_t i : members) wsum += fp[i].weight(x, y);
      if (wsum == 0.0) continue;
      const float on = lit.at(x, y), off = dark.at(x, y);
      if (!std::isfinite(on) || !std::isfinite(off)) {
        throw std::invalid_argument("verifier: non-finite luminance at pixel (" +
                                    std::to_string(x) + ", " + std::to_string(y) + ")");
      }
      const double omega = lit.pixel_solid_angle(x, y).value();
      const double excess = (static_cast<double>(on) - off) * omega;
      // X and Z excess: the white's share of the luminance excess plus the chroma planes'.
      double excess_x = white.x * excess, excess_z = white.z * excess;
      const std::size_t at = static_cast<std::size_t>(y) * w + x;
      if (lit.row_has_colour(y)) {
        excess_x += static_cast<double>(lit.chroma_x()[at]) * omega;
        excess_z += static_cast<double>(lit.chroma_z()[at]) * omega;
      }
      if (dark.row_has_colour(y)) {
        excess_x -= static_cast<double>(dark.chroma_x()[at]) * omega;
        excess_z -= static_cast<double>(dark.chroma_z()[at]) * omega;
      }
      for (std::size_t a = 0; a < g; ++a) {
        const double wa = fp[members[a]].weight(x, y);
        if (wa == 0.0) continue;
        fits.inside[members[a]] += wa;
        fits.background[members[a]] += wa * off;
        rhs[a] += wa * excess;
        rhs_x[a] += wa * excess_x;
        rhs_z[a] += wa * excess_z;
        for (std::size_t b = a; b < g; ++b) {
          const double wb = fp[members[b]].weight(x, y);
          gram[a * g + b] += wa * wb;
        }
      }
    }
  }
  for (std::size_t a = 0; a < g; ++a) {
    for (std::size_t b = 0; b < a; ++b) gram[a * g + b] = gram[b * g + a];
  }
  const std::vector<double> diag = [&] {
    std::vector<double> d(g);
    for (std::size_t a = 0; a < g; ++a) d[a] = gram[a * g + a];
    return d;
  }();
  const double largest = *std::max_element(diag.begin(), diag.end());
  std::vector<double> solution = rhs, solution_x = rhs_x, solution_z = rhs_z;
  bool solved = false;
  if (g <= kLargestJointFit && largest > 0.0) {
    std::vector<double> a = gram;
    solved = solve_spd(a, g, 1e-12 * largest, solution, inv);
    if (solved) cholesky_solve(a, g, solution_x), cholesky_solve(a, g, solution_z);
  }
  for (std::size_t a = 0; a < g; ++a) {
    const std::size_t i = members[a];
    if (solved) {
      fits.amplitude[i] = solution[a];
      fits.amplitude_x[i] = solution_x[a], fits.amplitude_z[i] = solution_z[a];
      fits.inflation[i] = diag[a] * inv[a];
    } else {
      const double d = diag[a] > 0.0 ? diag[a] : 1.0;
      fits.amplitude[i] = diag[a] > 0.0 ? rhs[a] / d : 0.0;
      fits.amplitude_x[i] = diag[a] > 0.0 ? rhs_x[a] / d : 0.0;
      fits.amplitude_z[i] = diag[a] > 0.0 ? rhs_z[a] / d : 0.0;
      fits.inflation[i] = g == 1 ? 1.0 : 1e30;
    }
  }
  for (const std::size_t i : members) fits.group[i] = root, fits.alone[i] = g == 1 ? 1 : 0;
}

// A light's measurement from its fit: what reached the eye, against the display's threshold at
// the background it was seen on; its colour; where its spot lies when it was fitted alone.
LightMeasurement measurement_of(const raster::HdrFrame& lit, const raster::HdrFrame& dark,
                                const DrawnLight& l, const Footprint& f, const Fits& fits,
                                std::size_t i, const ThresholdModel& threshold) {
  LightMeasurement m;
  m.group = fits.group[i];
  m.id = l.id, m.kind = l.kind, m.path = l.path, m.channel = l.channel;
  m.range_m = l.range_m, m.visibility = l.visibility, m.target_lx = l.target_lx;
  m.x_px = l.x_px, m.y_px = l.y_px;
  if (l.background_cd_m2 > 0.0) {
    m.intended_display_visibility =
        l.target_lx / threshold.threshold(CandelaPerM2(l.background_cd_m2)).value();
  }
  m.clipped = l.clipped;
  // What reached the eye: the fitted amplitude times the share of the footprint on the frame.
  m.delivered_lx = fits.amplitude[i] * fits.inside[i];
  m.background_cd_m2 =
      fits.inside[i] > 0.0 ? std::max(fits.background[i] / fits.inside[i], 1e-6) : 1e-6;
  m.display_threshold_lx = threshold.threshold(CandelaPerM2(m.background_cd_m2)).value();
  m.display_visibility = m.delivered_lx / m.display_threshold_lx;
  m.resolved = fits.inside[i] > 0.5 && fits.inflation[i] <= kMostVarianceInflation;
  m.seen = m.resolved && m.display_visibility >= 1.0;
  m.specified_colour = l.specified_colour, m.shown_colour = l.shown_colour;
  m.in_gamut = l.in_gamut, m.colour_drawn = l.colour_drawn;
  const double sum = fits.amplitude_x[i] + fits.amplitude[i] + fits.amplitude_z[i];
  if (m.resolved && std::isfinite(sum) && sum > 0.0 && fits.amplitude[i] > 0.0) {
    m.measured_colour =
        chromaticity_of({fits.amplitude_x[i], fits.amplitude[i], fits.amplitude_z[i]});
    m.colour_measured = true;
    m.colour_error_uv = delta_uv(m.measured_colour, m.shown_colour);
    m.colour_specified_error_uv = delta_uv(m.measured_colour, m.specified_colour);
  }
  if (!l.cut && m.resolved && fits.alone[i] != 0 && fits.amplitude[i] > 0.0) {
    locate(lit, dark, f, l, m);
  }
  if (l.cut) {  // known not drawn: nothing delivered, nothing to resolve
    m.cut = true, m.resolved = true, m.seen = false;
    m.delivered_lx = 0.0, m.display_visibility = 0.0;
    m.background_cd_m2 = l.background_cd_m2;
  }
  return m;
}

}  // namespace

std::vector<LightMeasurement> measure_lights(const raster::HdrFrame& lit,
                                             const raster::HdrFrame& dark,
                                             std::span<const DrawnLight> lights,
                                             const ThresholdModel& threshold) {
  if (lit.width() != dark.width() || lit.height() != dark.height()) {
    throw std::invalid_argument("verifier: the lit and dark frames differ in size");
  }
  const std::vector<Footprint> fp = footprints_of(lights);
  Fits fits(lights.size());
  for (const auto& [root, members] : overlap_groups(lights, fp)) {
    fit_group(lit, dark, fp, root, members, fits);
  }
  std::vector<LightMeasurement> out;
  out.reserve(lights.size());
  for (std::size_t i = 0; i < lights.size(); ++i) {
    out.push_back(measurement_of(lit, dark, lights[i], fp[i], fits, i, threshold));
  }
  return out;
}

ModeVerification verify_mode(const EmulatedFrame& frame, const ThresholdModel& threshold) {
  ModeVerification v;
  v.mode = frame.mode;
  for (const ChannelEmulation& ch : frame.channels) {
    if (ch.dark.width() != ch.composite.width()) {
      throw std::invalid_argument("verifier: the frame was emulated without its dark frame");
    }
    std::vector<LightMeasurement> m = measure_lights(ch.composite, ch.dark, ch.lights, threshold);
    v.lights.insert(v.lights.end(), m.begin(), m.end());
    v.raster_lights += ch.raster_lights;
    v.calligraphic_lights += ch.calligraphic_lights;
    v.shed_to_raster += ch.shed_to_raster;
    if (ch.beam.used_s >= v.beam_used_s) {
      v.beam_used_s = ch.beam.used_s;
      v.beam_budget_s = ch.beam.budget_s;
    }
    v.beam_overrun = v.beam_overrun || ch.beam.overrun;
  }
  v.lights_drawn = static_cast<int>(v.lights.size());
  for (const LightMeasurement& m : v.lights) {
    if (m.cut) ++v.lights_cut;
    if (!m.resolved) ++v.lights_unresolved;
    if (!m.seen) continue;
    ++v.lights_seen;
    double& far = v.farthest_seen_m[static_cast<std::size_t>(m.kind)];
    far = std::max(far, m.range_m);
  }
  v.rvr_seen_m = v.farthest_seen_m[static_cast<std::size_t>(LightKind::edge)];
  return v;
}

Verification verify(const HybridEmulator& emulator, const Conditions& conditions,
                    const EyePoint& eye, std::uint64_t frame_number, VerificationLimits limits) {
  std::vector<EmulatedFrame> frames;
  for (const DrawMode m : kDrawModes)
    frames.push_back(emulator.emulate(conditions, eye, m, frame_number));
  return verify_frames(frames, emulator.threshold(), conditions, limits);
}

Verification verify_frames(std::span<const EmulatedFrame> frames, const ThresholdModel& threshold,
                           const Conditions& conditions, VerificationLimits limits) {
  bool in_order = frames.size() == kDrawModeCount;
  for (std::size_t k = 0; in_order && k < kDrawModeCount; ++k) {
    in_order = frames[k].mode == kDrawModes[k];
  }
  if (!in_order) {
    throw std::invalid_argument(
        "verifier: give the raster, calligraphic, mixed and split frames, in order");
  }
  Verification out;
  const double rvr_set_m = conditions.rvr.value();
  out.rvr_set_m = rvr_set_m;
  out.edge_spacing_m = kEdgeLightSpacing.value();  // the generator's
  out.lights_govern = conditions.extinction.governing == GoverningLaw::allard;
  for (const EmulatedFrame& f : frames) out.modes.push_back(verify_mode(f, threshold));
  // Light by light: all-raster against all-calligraphic.
  const auto index = [](const ModeVerification& v) {
    std::unordered_map<std::uint32_t, const LightMeasurement*> by_id;
    for (const LightMeasurement& m : v.lights) by_id[m.id] = &m;
    return by_id;
  };
  const auto raster = index(out.modes[0]);
  const auto beam = index(out.modes[1]);
  for (const LightMeasurement& r : out.modes[0].lights) {
    const auto it = beam.find(r.id);
    if (it == beam.end()) continue;
    const LightMeasurement& c = *it->second;
    LightComparison cmp;
    cmp.id = r.id, cmp.kind = r.kind, cmp.range_m = r.range_m, cmp.visibility = r.visibility;
    cmp.raster_lx = r.delivered_lx, cmp.calligraphic_lx = c.delivered_lx;
    cmp.relative_error =
        r.delivered_lx > 0.0 ? std::fabs(c.delivered_lx - r.delivered_lx) / r.delivered_lx : 0.0;
    cmp.raster_clipped = r.clipped, cmp.calligraphic_clipped = c.clipped;
    if (r.resolved && c.resolved && r.clipped && !c.clipped && r.path == DisplayPath::raster &&
        c.path == DisplayPath::calligraphic) {
      ++out.above_raster_ceiling;
      if (!(c.delivered_lx > r.delivered_lx)) ++out.beam_fell_short;
    }
    cmp.compared = r.resolved && c.resolved && !r.clipped && !c.clipped && r.visibility >= 1.0 &&
                   r.path == DisplayPath::raster && c.path == DisplayPath::calligraphic;
    if (cmp.compared) {
      ++out.compared;
      out.max_energy_error = std::max(out.max_energy_error, cmp.relative_error);
    }
    const auto colour_seen = [&](const LightMeasurement& m) {
      return m.colour_drawn && m.colour_measured && m.in_gamut && !m.cut &&
             m.display_visibility >= limits.colour_least_visibility;
    };
    cmp.colour_compared = colour_seen(r) && colour_seen(c) && r.path == DisplayPath::raster &&
                          c.path == DisplayPath::calligraphic;
    if (cmp.colour_compared) {
      cmp.colour_error_uv = delta_uv(r.measured_colour, c.measured_colour);
      ++out.colour_paths_compared;
      out.colour_paths_max_error_uv = std::max(out.colour_paths_max_error_uv, cmp.colour_error_uv);
    }
    out.comparisons.push_back(cmp);
  }
  // Mixed and split: each light against the single-path mode of the path it took (a light cut
  // by the firmware in one and drawn in the other is a difference, not left out).
  const auto against_single = [&](const ModeVerification& mode) {
    double worst = 0.0;
    for (const LightMeasurement& m : mode.lights) {
      const auto& single = m.path == DisplayPath::raster ? raster : beam;
      const auto it = single.find(m.id);
      if (it == single.end()) continue;
      const LightMeasurement& s = *it->second;
      if (!m.resolved || !s.resolved || m.clipped || s.clipped || m.visibility < 1.0 ||
          !(s.delivered_lx > 0.0)) {
        continue;
      }
      worst = std::max(worst, std::fabs(m.delivered_lx - s.delivered_lx) / s.delivered_lx);
    }
    return worst;
  };
  out.mixed_max_energy_error = against_single(out.modes[2]);
  out.split_max_energy_error = against_single(out.modes[3]);
  out.energy_pass = out.compared > 0 && out.max_energy_error <= limits.energy_tolerance &&
                    out.mixed_max_energy_error <= limits.energy_tolerance &&
                    out.split_max_energy_error <= limits.energy_tolerance;
  // Colour: every mode's lights drawn in colour and seen well above threshold.
  for (const ModeVerification& mode : out.modes) {
    for (const LightMeasurement& m : mode.lights) {
      if (!m.colour_drawn || !m.colour_measured || m.cut ||
          m.display_visibility < limits.colour_least_visibility) {
        continue;
      }
      ++out.colour_checked;
      out.colour_max_error_uv = std::max(out.colour_max_error_uv, m.colour_error_uv);
      if (m.in_gamut) {
        ++out.colour_checked_in_gamut;
        out.colour_specified_max_error_uv =
            std::max(out.colour_specified_max_error_uv, m.colour_specified_error_uv);
      }
    }
  }
  out.colour_pass = out.colour_max_error_uv <= limits.colour_tolerance_uv &&
                    out.colour_specified_max_error_uv <= limits.colour_tolerance_uv &&
                    out.colour_paths_max_error_uv <= limits.colour_path_tolerance_uv;
  for (const ModeVerification& mode : out.modes) {
    for (const LightMeasurement& m : mode.lights) {
      if (!m.located || m.display_visibility < kLocatedLeastVisibility) continue;
      ++out.spots_located;
      out.max_position_error_px = std::max(out.max_position_error_px, m.position_error_px);
    }
  }
  out.position_pass = out.max_position_error_px <= limits.position_tolerance_px;
  out.beam_keeps_rising = out.above_raster_ceiling > 0 && out.beam_fell_short == 0;
  bool all = out.energy_pass && out.beam_fell_short == 0 && out.colour_pass && out.position_pass;
  for (std::size_t k = 0; k < out.modes.size(); ++k) {
    out.rvr_pass[k] = !out.lights_govern || std::fabs(out.modes[k].rvr_seen_m - rvr_set_m) <=
                                                limits.rvr_spacings * out.edge_spacing_m;
    all = all && out.rvr_pass[k] && !out.modes[k].beam_overrun;
  }
  out.pass = all;
  return out;
}

}  // namespace caligo::emulator
