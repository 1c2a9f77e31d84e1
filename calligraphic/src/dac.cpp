#include "caligo/calligraphic/dac.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "tables.hpp"

namespace caligo::calligraphic {
namespace {

// The most points the blanking delay may span (the drive is shifted through a buffer this long).
constexpr std::uint32_t kMaxDelayPoints = 256;

std::int16_t to_dac(std::int16_t code, double scale) {
  const double v = std::round(static_cast<double>(code) * scale);
  return static_cast<std::int16_t>(std::clamp(v, -32768.0, 32767.0));
}

}  // namespace

void DacModel::validate() const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(point_rate_pps) || point_rate_pps > 1e6) {
    throw ProjectorError("dac: point_rate_pps must lie in (0, 1e6] points/s");
  }
  if (!positive(field_rate_hz) || field_rate_hz > point_rate_pps) {
    throw ProjectorError("dac: field_rate_hz must lie in (0, point_rate_pps] Hz");
  }
  if (point_rate_pps / field_rate_hz > 1e6) {
    throw ProjectorError("dac: a field of more than 1e6 points (point_rate_pps / field_rate_hz)");
  }
  if (intensity_bits < 1 || intensity_bits > 16) {
    throw ProjectorError("dac: intensity_bits must lie in 1..16");
  }
  if (!positive(peak_illuminance_lx)) throw ProjectorError("dac: peak_illuminance_lx must be > 0");
  if (!std::isfinite(x_scale) || !std::isfinite(y_scale) || std::abs(x_scale) > 1.0 ||
      std::abs(y_scale) > 1.0 || x_scale == 0.0 || y_scale == 0.0) {
    throw ProjectorError("dac: x_scale and y_scale must lie in [-1, 1], not 0");
  }
  check_rising(scanner_settle, "scanner_settle");
  if (scanner_settle.front().first != 0.0) {
    throw ProjectorError("dac: scanner_settle must start at step 0");
  }
  if (settle_points(2.0) > 65535) {
    throw ProjectorError(
        "dac: scanner_settle: a full-scale step settles in more than 65535 points");
  }
  if (!std::isfinite(blanking_delay_s) || blanking_delay_s < 0.0 ||
      blanking_delay_s * point_rate_pps > kMaxDelayPoints) {
    throw ProjectorError("dac: blanking_delay_s must lie in 0.." + std::to_string(kMaxDelayPoints) +
                         " points");
  }
  if (min_dwell_points < 1 || min_dwell_points > 1000) {
    throw ProjectorError("dac: min_dwell_points must lie in 1..1000");
  }
}

std::size_t DacModel::points_per_field() const {
  return static_cast<std::size_t>(std::llround(point_rate_pps / field_rate_hz));
}

std::uint32_t DacModel::settle_points(double distance) const {
  const double s = interpolate(scanner_settle, distance) * point_rate_pps;
  // A point's worth of rounding in the table's seconds is not a point more.
  return s <= 0.0 ? 0u : static_cast<std::uint32_t>(std::ceil(s - 1e-9));
}

std::uint32_t DacModel::blanking_delay_points() const {
  return static_cast<std::uint32_t>(std::lround(blanking_delay_s * point_rate_pps));
}

DacFieldConverter::DacFieldConverter(const DacModel& dac, const CalligraphicProjector& projector)
    : dac_(dac),
      encoding_(projector.encoding()),
      weights_(projector.gun_luminance()),
      points_per_field_(dac.points_per_field()),
      delay_points_(dac.blanking_delay_points()),
      e1_(dac.point_energy()) {
  dac_.validate();
  for (std::size_t n = 1; n < reciprocal_.size(); ++n)
    reciprocal_[n] = 1.0 / static_cast<double>(n);
  for (std::size_t e = 0; e < code_scale_.size(); ++e) {
    code_scale_[e] = std::ldexp(encoding_.lsb(), static_cast<int>(e));
  }
  settle_by_step_.resize(65536);
  for (std::size_t d = 0; d < settle_by_step_.size(); ++d) {
    settle_by_step_[d] =
        static_cast<std::uint16_t>(dac_.settle_points(static_cast<double>(d) / 32767.0));
  }
}

double DacFieldConverter::energy(const DacPoint& p) const {
  const double max = dac_.max_level();
  // The DAC's level of each laser, from its 16-bit value (exact: see DacPoint).
  const auto level = [&](std::uint16_t v) { return std::round(v * max / 65535.0) / max; };
  return e1_ * (weights_[0] * level(p.r) + weights_[1] * level(p.g) + weights_[2] * level(p.b));
}

DacFieldReport DacFieldConverter::convert(std::span<const protocol::WirePoint> field,
                                          std::vector<DacPoint>& out) const {
  // Written for speed (issue 20: 4000 points in 50 us), in two passes. The first works out each
  // light alone — its position, settle points, lit points and drive, its delivered energy — with
  // no branch but the loop's, so that the divisions of successive lights overlap; the second
  // lays the runs of points out in order and cuts at the field's end. Runs are written two
  // points at a time into slack at the end of `out` (cut off before returning).
  DacFieldReport rep;
  plan_lights(field);
  lay_out(field, out, rep);
  rep.field_s = static_cast<double>(points_per_field_) / dac_.point_rate_pps;
  return rep;
}

// The first pass: each light alone — its position, settle points, lit points and drive, its
// delivered energy — with no branch but the loop's, so that the divisions of successive lights
// overlap.
void DacFieldConverter::plan_lights(std::span<const protocol::WirePoint> field) const {
  const std::size_t total = points_per_field_;
  const std::size_t n_in = field.size();
  lights_.resize(n_in);
  Light* L = lights_.data();
  const double max = dac_.max_level();
  const double to16 = 65535.0 / max;
  const double gun_to_level = max / 65535.0;
  const double inv_e1 = 1.0 / e1_;
  const double w0 = weights_[0] / 65535.0, w1 = weights_[1] / 65535.0, w2 = weights_[2] / 65535.0;
  const double delivered_per_level = e1_ / max;
  const auto min_lit = static_cast<std::int64_t>(dac_.min_dwell_points);
  const bool scaled = dac_.x_scale != 1.0 || dac_.y_scale != 1.0;
  const std::uint16_t* settle_of = settle_by_step_.data();
  const auto step = [](int ax, int ay, int bx, int by) {
    return static_cast<std::size_t>(std::max(std::abs(ax - bx), std::abs(ay - by)));
  };
  // Levels are >= 0: truncating x + 0.5 rounds (and needs no floor, which the baseline x86-64
  // instruction set lacks).
  const auto nearest = [](double v) {
    return static_cast<double>(static_cast<std::int64_t>(v + 0.5));
  };
  std::int16_t px = 0, py = 0;  // the beam starts the field at park
  for (std::size_t j = 0; j < n_in; ++j) {
    const protocol::WirePoint& w = field[j];
    std::int16_t x = w.x, y = w.y;
    if (scaled) x = to_dac(w.x, dac_.x_scale), y = to_dac(w.y, dac_.y_scale);
    // White (every gun full) carries the whole of the white's luminance: s = 1, no division.
    const bool full = w.gun[0] == protocol::kFullGun && w.gun[1] == protocol::kFullGun &&
                      w.gun[2] == protocol::kFullGun;
    const double share = full ? 1.0 : w0 * w.gun[0] + w1 * w.gun[1] + w2 * w.gun[2];
    const bool dark = w.blank || !(share > 0.0);
    // E(code) = E_lsb (1 + m / 2048) 2^e (protocol/intensity_code.hpp), 2^e E_lsb from a table.
    const double energy =
        code_scale_[w.code >> protocol::kMantissaBits] *
        (1.0 + (w.code & ((1u << protocol::kMantissaBits) - 1u)) * (1.0 / 2048.0));
    const double white = full ? energy : energy / (dark ? 1.0 : share);
    // (Bounded before it becomes an integer: a light of more than two fields of points is cut.)
    const double points = std::min(white * inv_e1, 2.0 * static_cast<double>(total) + 2.0);
    auto n = static_cast<std::int64_t>(points);
    n += static_cast<double>(n) < points * (1.0 - 1e-12) ? 1 : 0;  // ceil
    n = std::max(n, min_lit);
    const auto lit = static_cast<double>(n);
    // The drive: level = white / (lit e1) of full, each laser its gun's share of it, quantised
    // (1 / lit from a table for the common short dwells).
    const double level = std::min(1.0, n < kReciprocals ? points * reciprocal_[n] : points / lit);
    const double qi = nearest(level * max);
    const auto i16 = static_cast<std::uint16_t>(qi * to16 + 0.5);
    Light& l = L[j];
    double q_luminance = qi;  // Σ w_k q_k: every laser at the intensity's level for white
    if (full) {
      l.point = DacPoint{x, y, i16, i16, i16, i16};
    } else {
      const double per_gun = level * gun_to_level;
      const double qr = nearest(per_gun * w.gun[0]);
      const double qg = nearest(per_gun * w.gun[1]);
      const double qb = nearest(per_gun * w.gun[2]);
      l.point = DacPoint{x,
                         y,
                         static_cast<std::uint16_t>(qr * to16 + 0.5),
                         static_cast<std::uint16_t>(qg * to16 + 0.5),
                         static_cast<std::uint16_t>(qb * to16 + 0.5),
                         i16};
      q_luminance = weights_[0] * qr + weights_[1] * qg + weights_[2] * qb;
    }
    l.settle = settle_of[step(px, py, x, y)];
    l.home = settle_of[step(x, y, 0, 0)];
    l.lit = dark ? 0u : static_cast<std::uint32_t>(lit);
    l.energy = energy;
    l.delivered = dark ? 0.0 : delivered_per_level * lit * q_luminance;
    px = x, py = y;
  }
}

// The second pass: the runs of points laid out in order, cut at the field's end, each lit run's
// drive `delay_points_` ahead of its positions.
void DacFieldConverter::lay_out(std::span<const protocol::WirePoint> field,
                                std::vector<DacPoint>& out, DacFieldReport& rep) const {
  const std::size_t total = points_per_field_;
  const std::size_t n_in = field.size();
  const Light* L = lights_.data();
  out.resize(total + 2);
  DacPoint* o = out.data();
  // A run of n points at o + k, two at a time (the last pair may run into the slack), blanked.
  const auto run = [o](std::size_t k, std::uint32_t n, std::int16_t x, std::int16_t y) {
    const DacPoint p{x, y, 0, 0, 0, 0};
    for (std::uint32_t m = 0; m < n; m += 2) o[k + m] = p, o[k + m + 1] = p;
  };
  // The lasers light delay_points after they are driven: a lit run's drive goes out that many
  // points before its positions, around the field (it is drawn again and again). Every point is
  // first written blanked, then each lit run's drive d points back — over points already
  // written; what falls before the field's start goes to its end once the padding is in.
  const std::size_t d = std::min<std::size_t>(delay_points_, total);
  struct Wrapped {
    std::size_t at;
    DacPoint drive;
  };
  std::array<Wrapped, kMaxDelayPoints> wrapped;
  std::size_t n_wrapped = 0;
  const auto drive = [&](std::size_t k, std::uint32_t n, const DacPoint& p) {
    for (std::uint32_t m = 0; m < n; ++m) {
      if (k + m >= d) {
        DacPoint& q = o[k + m - d];
        q.r = p.r, q.g = p.g, q.b = p.b, q.i = p.i;
      } else {
        wrapped[n_wrapped++] = {total - d + k + m, p};
      }
    }
  };
  std::size_t k = 0;
  double worst_abs = 0.0;  // |delivered - E| / E of the worst light
  for (std::size_t j = 0; j < n_in; ++j) {
    const Light& l = L[j];
    // It must leave room for the way back to park, so the next pass starts where it expects.
    if (k + l.settle + l.lit + l.home > total) {
      for (std::size_t r = j; r < n_in; ++r) rep.cut += !field[r].blank;
      break;
    }
    run(k, l.settle + l.lit, l.point.x, l.point.y);
    k += l.settle;
    rep.settle_points += l.settle;
    if (l.lit == 0) continue;
    drive(k, l.lit, l.point);
    k += l.lit;
    rep.lit_points += l.lit;
    ++rep.lights;
    rep.energy_lx += l.delivered;
    if (std::abs(l.delivered - l.energy) > worst_abs * l.energy) {
      rep.worst_energy_error = l.delivered / l.energy - 1.0;
      worst_abs = std::abs(rep.worst_energy_error);
      rep.worst_point = static_cast<std::uint32_t>(j);
    }
  }
  rep.pad_points = total - k;
  std::fill(o + k, o + total, DacPoint{});
  for (std::size_t w = 0; w < n_wrapped; ++w) {
    DacPoint& q = o[wrapped[w].at];
    const DacPoint& p = wrapped[w].drive;
    q.r = p.r, q.g = p.g, q.b = p.b, q.i = p.i;
  }
  out.resize(total);
}

std::optional<DacModel> parse_dac_model(std::string_view text, const std::string& source) {
  const Reader in(source);
  const toml::table doc = in.parse(text);
  const toml::table* t = in.optional_table(doc, "dac");
  if (t == nullptr) return std::nullopt;
  in.refuse_unknown_keys(
      *t, {"point_rate_pps", "field_rate_hz", "intensity_bits", "peak_illuminance_lx", "scale",
           "scanner_settle", "blanking_delay_s", "min_dwell_points"});
  DacModel m;
  m.name = in.optional_string(doc, "name").value_or(source);
  m.point_rate_pps = in.number_in(*t, "point_rate_pps", 1.0, 1e6, m.point_rate_pps);
  m.field_rate_hz = in.number_in(*t, "field_rate_hz", 1e-3, 1e6, m.field_rate_hz);
  m.intensity_bits = static_cast<int>(in.number_in(*t, "intensity_bits", 1, 16, m.intensity_bits));
  m.peak_illuminance_lx =
      in.number_in(*t, "peak_illuminance_lx", 1e-12, 1e12, m.peak_illuminance_lx);
  if (const toml::node* node = t->get("scale")) {
    const toml::array* a = node->as_array();
    if (a == nullptr || a->size() != 2 || !a->get(0)->value<double>() ||
        !a->get(1)->value<double>()) {
      in.fail(*node, "scale", "must be [x, y] with two numbers");
    }
    m.x_scale = *a->get(0)->value<double>(), m.y_scale = *a->get(1)->value<double>();
  }
  m.scanner_settle = pairs(in, *t, "scanner_settle", m.scanner_settle);
  m.blanking_delay_s = in.number_in(*t, "blanking_delay_s", 0.0, 1.0, m.blanking_delay_s);
  m.min_dwell_points =
      static_cast<int>(in.number_in(*t, "min_dwell_points", 1, 1000, m.min_dwell_points));
  try {
    m.validate();
  } catch (const ProjectorError& e) {
    throw ProjectorError(in.where(*t, "dac") + ": " + e.what());
  }
  return m;
}

std::string_view default_dac_model_toml() {
  return R"(# caligo's embedded default laser DAC (the [dac] table of a display file, docs/dac.md).
format = "caligo.display"
version = 1
name = "caligo default: Ether Dream laser DAC, 30 000 points/s, 60 fields/s"

[dac]
point_rate_pps = 30000
field_rate_hz = 60
intensity_bits = 16
peak_illuminance_lx = 1.0
scale = [1.0, 1.0]
# A 30 kpps (ILDA test pattern at 8 degrees) galvo pair's settling, caligo's figures.
scanner_settle = [[0.0, 0.0], [0.01, 33e-6], [0.1, 100e-6], [0.5, 250e-6], [2.0, 600e-6]]
blanking_delay_s = 100e-6
min_dwell_points = 1
)";
}

DacModel default_dac_model() {
  return *parse_dac_model(default_dac_model_toml(), "<default dac>");
}

}  // namespace caligo::calligraphic
