#include "caligo/core/scheduler.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <thread>

#include "caligo/core/atmosphere.hpp"

namespace caligo {
namespace {

constexpr double kDeg = kPi / 180.0;
constexpr int kMaxChannels = 16;

// e^x for x <= 0 in single precision, written so that the compiler can vectorise the loop that
// calls it: x = n ln 2 + r with |r| <= ln2/2 (Cody-Waite split of ln 2), e^r by its Taylor
// polynomial to r⁶ (relative error < 2e-7, float's own precision), 2^n put into the exponent.
// Below -87 (e^x < 1.6e-38) the result is 0, as an illuminance that small is.
inline float exp_nonpositive(float x) {
  const float clamped = x < -87.0f ? -87.0f : x;
  const float n = (clamped * 1.44269504f + 12582912.0f) - 12582912.0f;  // round to nearest
  const float r = (clamped - n * 0.693145752f) - n * 1.42860677e-6f;
  const float p =
      1.0f + r * (1.0f + r * (0.5f + r * (1.0f / 6 + r * (1.0f / 24 + r * (1.0f / 120 +
                                                                          r * (1.0f / 720))))));
  const std::int32_t bits = (static_cast<std::int32_t>(n) + 127) << 23;
  const float scale = std::bit_cast<float>(bits);
  return x < -87.0f ? 0.0f : p * scale;
}

// Per-definition constants of a frame.
struct DefinitionFrame {
  float intensity_cd;  // rated intensity at the frame's step
  float inv_tan_h[3], inv_tan_v[3];
  bool omni;
};

struct ChannelFrame {
  float rx, ry, rz, ux, uy, uz, fx, fy, fz;
  float tan_h, tan_v;
};

struct Scratch {
  std::unique_ptr<float[]> visibility, illuminance, intensity, range;
  std::unique_ptr<std::uint16_t[]> mask;  // bit c: inside channel c's frustum
};

}  // namespace

std::string_view to_string(DisplayPath p) {
  return p == DisplayPath::raster ? "raster" : "calligraphic";
}

LightpointScheduler::LightpointScheduler(const Scene& scene, std::vector<Channel> channels,
                                         SchedulerOptions options)
    : definitions_(scene.definitions), channels_(std::move(channels)), options_(options) {
  scene.validate();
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
    x_[k] = p.east_m, y_[k] = p.north_m, z_[k] = p.up_m;
    fx_[k] = static_cast<float>(f[0]), fy_[k] = static_cast<float>(f[1]);
    fz_[k] = static_cast<float>(f[2]);
    rx_[k] = static_cast<float>(r[0]), ry_[k] = static_cast<float>(r[1]);
    ux_[k] = static_cast<float>(u[0]), uy_[k] = static_cast<float>(u[1]);
    uz_[k] = static_cast<float>(u[2]);
    flash_phase_[k] = static_cast<float>(p.flash_phase_s);
    id_[k] = p.id;
    kind_[k] = p.kind;
    const std::size_t c = cell[order[k]];
    if (runs_.empty() || cell[order[k - 1]] != c || runs_.back().definition != p.definition) {
      runs_.push_back({static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(k + 1),
                       p.definition});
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

double LightpointScheduler::cull_radius_m(const FrameConditions& f) const {
  const Lux cull_threshold = f.threshold * options_.cull_visibility_ratio;
  double radius = 0.0;
  for (const LightDefinition& d : definitions_) {
    const Candela i = intensity_at_step(d.intensity, f.light_step, f.step_table);
    radius = std::max(radius, allard_range(i, f.sigma, cull_threshold).value());
  }
  return radius;
}

FrameSchedule LightpointScheduler::schedule(const FrameConditions& f) const {
  if (!std::isfinite(f.sigma.value()) || f.sigma.value() < 0.0) {
    throw std::invalid_argument("schedule: sigma must be finite and >= 0");
  }
  if (!std::isfinite(f.threshold.value()) || !(f.threshold.value() > 0.0)) {
    throw std::invalid_argument("schedule: threshold illuminance must be finite and > 0");
  }
  if (!std::isfinite(f.eye.east_m) || !std::isfinite(f.eye.north_m) || !std::isfinite(f.eye.up_m) ||
      !std::isfinite(f.time_s) || !(f.frame_s > 0.0)) {
    throw std::invalid_argument("schedule: eye position, time and frame period must be finite");
  }
  FrameSchedule out;
  out.channels.resize(channels_.size());
  out.counts.lights_total = static_cast<int>(id_.size());
  const double radius = cull_radius_m(f);
  out.cull_radius_m = radius;

  std::vector<DefinitionFrame> defs(definitions_.size());
  for (std::size_t d = 0; d < defs.size(); ++d) {
    const LightDefinition& ld = definitions_[d];
    defs[d].intensity_cd = static_cast<float>(
        intensity_at_step(ld.intensity, f.light_step, f.step_table).value());
    const double a[3] = {ld.beam.main_horizontal_deg, ld.beam.half_horizontal_deg,
                         ld.beam.tenth_horizontal_deg};
    const double b[3] = {ld.beam.main_vertical_deg, ld.beam.half_vertical_deg,
                         ld.beam.tenth_vertical_deg};
    for (int k = 0; k < 3; ++k) {
      defs[d].inv_tan_h[k] = static_cast<float>(1.0 / std::tan(a[k] * kDeg));
      defs[d].inv_tan_v[k] = static_cast<float>(1.0 / std::tan(b[k] * kDeg));
    }
    defs[d].omni = ld.beam.omnidirectional;
  }
  std::vector<ViewBasis> views;
  std::vector<ChannelFrame> chans;
  for (const Channel& c : channels_) {
    const ViewBasis v = channel_basis(f.eye, c);
    views.push_back(v);
    chans.push_back({static_cast<float>(v.right[0]), static_cast<float>(v.right[1]),
                     static_cast<float>(v.right[2]), static_cast<float>(v.up[0]),
                     static_cast<float>(v.up[1]), static_cast<float>(v.up[2]),
                     static_cast<float>(v.forward[0]), static_cast<float>(v.forward[1]),
                     static_cast<float>(v.forward[2]),
                     static_cast<float>(std::tan(c.horizontal_fov_deg * kDeg / 2.0)),
                     static_cast<float>(std::tan(c.vertical_fov_deg * kDeg / 2.0))});
  }

  // The runs in reach: cell rows that the square around the eye covers.
  std::vector<Run> runs;
  {
    const auto clamp_cell = [](double v, int n) {
      return static_cast<int>(std::clamp(std::floor(v), 0.0, static_cast<double>(n - 1)));
    };
    const double ex = f.eye.east_m - grid_x0_, ey = f.eye.north_m - grid_y0_;
    if (ex + radius >= 0 && ey + radius >= 0 && ex - radius <= nx_ * cell_ &&
        ey - radius <= ny_ * cell_ && !id_.empty()) {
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
    }
  }

  const std::size_t n = id_.size();
  Scratch s;
  s.visibility.reset(new float[n]);
  s.illuminance.reset(new float[n]);
  s.intensity.reset(new float[n]);
  s.range.reset(new float[n]);
  s.mask.reset(new std::uint16_t[n]);

  const float sigma = static_cast<float>(f.sigma.value());
  const float inv_threshold = static_cast<float>(1.0 / f.threshold.value());
  const float cull_ratio = static_cast<float>(options_.cull_visibility_ratio);
  const int channel_count = static_cast<int>(chans.size());

  // Pass 1 over one run: beam, Allard, visibility, frustum. Plain float arithmetic on arrays, no
  // calls and no branches, so that it vectorises.
  const auto evaluate_run = [&](const Run& run) {
    const DefinitionFrame& d = defs[run.definition];
    const float i0 = d.intensity_cd;
    const float h1 = d.inv_tan_h[0], h2 = d.inv_tan_h[1], h3 = d.inv_tan_h[2];
    const float v1 = d.inv_tan_v[0], v2 = d.inv_tan_v[1], v3 = d.inv_tan_v[2];
    const bool omni = d.omni;
    for (std::uint32_t k = run.begin; k < run.end; ++k) {
      // From the light to the eye, in float once the large coordinates have cancelled.
      const float vx = static_cast<float>(f.eye.east_m - x_[k]);
      const float vy = static_cast<float>(f.eye.north_m - y_[k]);
      const float vz = static_cast<float>(f.eye.up_m - z_[k]);
      const float r2 = std::max(vx * vx + vy * vy + vz * vz, 1e-6f);
      const float r = std::sqrt(r2);
      const float fc = vx * fx_[k] + vy * fy_[k] + vz * fz_[k];
      const float rc = vx * rx_[k] + vy * ry_[k];
      const float uc = vx * ux_[k] + vy * uy_[k] + vz * uz_[k];
      // Beam: tangent-plane coordinates and the elliptical radii of the three curves
      // (see BeamPattern::fraction for the model).
      const float fpos = std::max(fc, 1e-9f * r);
      const float x = rc / fpos;
      const float y = uc / std::sqrt(fpos * fpos + rc * rc);
      const float rho1 = std::sqrt((x * h1) * (x * h1) + (y * v1) * (y * v1));
      const float rho2 = std::sqrt((x * h2) * (x * h2) + (y * v2) * (y * v2));
      const float rho3 = std::sqrt((x * h3) * (x * h3) + (y * v3) * (y * v3));
      const float q1 = 1.0f / std::max(rho1, 1e-20f);
      const float q2 = 1.0f / std::max(rho2, 1e-20f);
      const float q3 = 1.0f / std::max(rho3, 1e-20f);
      const float q4 = 2.0f * q3 - q2;
      const float s1 = 1.0f - 0.5f * (1.0f - q1) / std::max(q2 - q1, 1e-20f);
      const float s2 = 0.5f - 0.4f * (1.0f - q2) / std::max(q3 - q2, 1e-20f);
      const float s3 = 0.1f * std::max(q4 - 1.0f, 0.0f) / std::max(q4 - q3, 1e-20f);
      float frac = rho1 <= 1.0f ? 1.0f : (rho2 <= 1.0f ? s1 : (rho3 <= 1.0f ? s2 : s3));
      frac = fc > 0.0f ? frac : 0.0f;
      frac = omni ? 1.0f : frac;
      const float intensity = i0 * frac;
      const float e = intensity * exp_nonpositive(-sigma * r) / r2;
      s.intensity[k] = intensity;
      s.illuminance[k] = e;
      s.visibility[k] = e * inv_threshold;
      s.range[k] = r;
      // Frusta: the light as seen from the eye is -v.
      std::uint16_t mask = 0;
      for (int c = 0; c < channel_count; ++c) {
        const ChannelFrame& ch = chans[c];
        const float zc = -(vx * ch.fx + vy * ch.fy + vz * ch.fz);
        const float xc = -(vx * ch.rx + vy * ch.ry + vz * ch.rz);
        const float yc = -(vx * ch.ux + vy * ch.uy + vz * ch.uz);
        const bool inside =
            zc > 1e-3f && std::fabs(xc) <= ch.tan_h * zc && std::fabs(yc) <= ch.tan_v * zc;
        mask = static_cast<std::uint16_t>(mask | (inside ? 1u << c : 0u));
      }
      s.mask[k] = mask;
    }
  };

  // Pass 2: the lights in view, bright enough, and lit this frame become scheduled lights.
  struct Part {
    std::vector<ScheduledLight> lights;
    FrameCounts counts;
    std::array<double, kLightKindCount> farthest{};
  };
  const auto collect_run = [&](const Run& run, Part& part) {
    const LightDefinition& ld = definitions_[run.definition];
    for (std::uint32_t k = run.begin; k < run.end; ++k) {
      ++part.counts.evaluated;
      const std::uint16_t mask = s.mask[k];
      if (mask == 0) continue;
      ++part.counts.in_view;
      if (!(s.visibility[k] >= cull_ratio)) continue;
      if (ld.flash && !ld.flash->on_during(f.time_s, f.frame_s, flash_phase_[k])) {
        ++part.counts.flash_off;
        continue;
      }
      // Exactly one channel draws it: the one whose centre it is nearest.
      int best = -1;
      ScreenPoint best_point;
      for (int c = 0; c < channel_count; ++c) {
        if ((mask & (1u << c)) == 0) continue;
        const ScreenPoint p = project(views[c], channels_[c], f.eye, x_[k], y_[k], z_[k]);
        if (best < 0 || p.centrality < best_point.centrality) best = c, best_point = p;
      }
      ScheduledLight l;
      l.id = id_[k];
      l.definition = run.definition;
      l.kind = kind_[k];
      l.path = DisplayPath::raster;
      l.channel = static_cast<std::uint16_t>(best);
      l.range_m = s.range[k];
      l.intensity_cd = s.intensity[k];
      l.illuminance_lx = s.illuminance[k];
      l.visibility_ratio = s.visibility[k];
      l.screen_x_px = best_point.x_px;
      l.screen_y_px = best_point.y_px;
      l.angular_size_arcmin = to_arc_minutes(Radians(ld.lens_diameter.value() / l.range_m));
      if (l.visibility_ratio >= 1.0) {
        ++part.counts.visible;
        double& far = part.farthest[static_cast<int>(l.kind)];
        far = std::max(far, l.range_m);
      }
      part.lights.push_back(l);
    }
  };

  // Split the runs into contiguous parts of about equal light counts, one per thread.
  const int threads = std::max(1, std::min<int>(options_.threads, static_cast<int>(runs.size())));
  std::size_t total = 0;
  for (const Run& r : runs) total += r.end - r.begin;
  std::vector<std::size_t> part_first(threads + 1, runs.size());
  part_first[0] = 0;
  {
    std::size_t acc = 0;
    int p = 1;
    for (std::size_t r = 0; r < runs.size() && p < threads; ++r) {
      acc += runs[r].end - runs[r].begin;
      if (acc * threads >= total * p) part_first[p++] = r + 1;
    }
  }
  std::vector<Part> parts(threads);
  const auto work = [&](int p) {
    for (std::size_t r = part_first[p]; r < part_first[p + 1]; ++r) evaluate_run(runs[r]);
    for (std::size_t r = part_first[p]; r < part_first[p + 1]; ++r) collect_run(runs[r], parts[p]);
  };
  if (threads == 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (int p = 0; p < threads; ++p) pool.emplace_back(work, p);
    for (std::thread& t : pool) t.join();
  }

  // Join the parts in order, then assign paths per channel.
  std::vector<std::vector<ScheduledLight>> per_channel(channels_.size());
  for (const Part& part : parts) {
    out.counts.evaluated += part.counts.evaluated;
    out.counts.in_view += part.counts.in_view;
    out.counts.visible += part.counts.visible;
    out.counts.flash_off += part.counts.flash_off;
    for (int k = 0; k < kLightKindCount; ++k) {
      out.farthest_visible_m[k] = std::max(out.farthest_visible_m[k], part.farthest[k]);
    }
    for (const ScheduledLight& l : part.lights) per_channel[l.channel].push_back(l);
  }
  for (std::size_t c = 0; c < channels_.size(); ++c) {
    std::vector<ScheduledLight>& lights = per_channel[c];
    ChannelLights& lists = out.channels[c];
    // Candidates for calligraphic drawing, most significant first (then brightest, then id).
    std::vector<std::size_t> candidates;
    for (std::size_t i = 0; i < lights.size(); ++i) {
      if (channels_[c].calligraphic && definitions_[lights[i].definition].mode != DisplayMode::raster) {
        candidates.push_back(i);
      }
    }
    std::sort(candidates.begin(), candidates.end(), [&](std::size_t a, std::size_t b) {
      const int sa = definitions_[lights[a].definition].significance;
      const int sb = definitions_[lights[b].definition].significance;
      if (sa != sb) return sa > sb;
      if (lights[a].visibility_ratio != lights[b].visibility_ratio) {
        return lights[a].visibility_ratio > lights[b].visibility_ratio;
      }
      return lights[a].id < lights[b].id;
    });
    const double cost = options_.calligraphic_point_cost_s;
    const auto fit = static_cast<std::size_t>(
        std::floor(channels_[c].calligraphic_budget_s / cost + 1e-9));
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      if (k < fit) {
        lights[candidates[k]].path = DisplayPath::calligraphic;
      } else {
        ++lists.shed_to_raster;
      }
    }
    for (const ScheduledLight& l : lights) {
      (l.path == DisplayPath::calligraphic ? lists.calligraphic : lists.raster).push_back(l);
    }
    const auto by_id = [](const ScheduledLight& a, const ScheduledLight& b) { return a.id < b.id; };
    std::sort(lists.raster.begin(), lists.raster.end(), by_id);
    std::sort(lists.calligraphic.begin(), lists.calligraphic.end(), by_id);
    lists.calligraphic_estimated_s = static_cast<double>(lists.calligraphic.size()) * cost;
    out.counts.raster += static_cast<int>(lists.raster.size());
    out.counts.calligraphic += static_cast<int>(lists.calligraphic.size());
    out.counts.shed_to_raster += lists.shed_to_raster;
  }
  out.counts.culled = out.counts.lights_total - out.counts.raster - out.counts.calligraphic;
  return out;
}

}  // namespace caligo
