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
  // Written for speed (issue 20: 4000 points in 50 us): no division where a product does, the
  // runs of equal points written a block at a time into slack at the end of `out` (cut off
  // before returning), the worst error's division only when it may be the worst.
  DacFieldReport rep;
  const std::size_t total = points_per_field_;
  constexpr std::size_t kBlock = 2;
  out.resize(total + kBlock);
  DacPoint* o = out.data();
  const double max = dac_.max_level();
  const double to16 = 65535.0 / max;
  const double gun_to_level = max / 65535.0;
  const double inv_e1 = 1.0 / e1_;
  const double w0 = weights_[0] / 65535.0, w1 = weights_[1] / 65535.0, w2 = weights_[2] / 65535.0;
  const double delivered_per_level = e1_ / max;
  const auto min_lit = static_cast<std::uint32_t>(dac_.min_dwell_points);
  const bool scaled = dac_.x_scale != 1.0 || dac_.y_scale != 1.0;
  // A run of n equal points at o + k: whole blocks of kBlock (the last may run into the slack).
  const auto run = [&](std::size_t k, std::uint32_t n, const DacPoint& p) {
    std::size_t m = 0;
    do {
      for (std::size_t b = 0; b < kBlock; ++b) o[k + m + b] = p;
      m += kBlock;
    } while (m < n);
  };
  std::size_t k = 0;
  std::int16_t px = 0, py = 0;  // the beam starts the field at park
  const std::uint16_t* settle_of = settle_by_step_.data();
  const auto step = [](int ax, int ay, int bx, int by) {
    return static_cast<std::size_t>(std::max(std::abs(ax - bx), std::abs(ay - by)));
  };
  double worst_abs = 0.0;  // |delivered - E| / E of the worst light
  for (std::size_t j = 0; j < field.size(); ++j) {
    const protocol::WirePoint& w = field[j];
    std::int16_t x = w.x, y = w.y;
    if (scaled) x = to_dac(w.x, dac_.x_scale), y = to_dac(w.y, dac_.y_scale);
    const std::uint32_t settle = settle_of[step(px, py, x, y)];
    const double share = w0 * w.gun[0] + w1 * w.gun[1] + w2 * w.gun[2];
    const bool dark = w.blank || !(share > 0.0);
    std::uint32_t lit = 0;
    double energy = 0.0, white = 0.0;
    if (!dark) {
      // E(code) = E_lsb (1 + m / 2048) 2^e (protocol/intensity_code.hpp), 2^e E_lsb from a table.
      energy = code_scale_[w.code >> protocol::kMantissaBits] *
               (1.0 + (w.code & ((1u << protocol::kMantissaBits) - 1u)) * (1.0 / 2048.0));
      white = energy / share;
      const double points = white * inv_e1;
      lit = static_cast<std::uint32_t>(points);
      lit += static_cast<double>(lit) < points * (1.0 - 1e-12);  // ceil
      lit = std::max(lit, min_lit);
    }
    // It must leave room for the way back to park, so the next pass starts where it expects.
    const std::uint32_t home = settle_of[step(x, y, 0, 0)];
    if (k + settle + lit + home > total) {
      for (std::size_t r = j; r < field.size(); ++r) rep.cut += !field[r].blank;
      break;
    }
    if (settle > 0) run(k, settle, DacPoint{x, y, 0, 0, 0, 0});
    k += settle;
    rep.settle_points += settle;
    px = x, py = y;
    if (dark) continue;
    // The drive: level = white / (lit e1) of full, each laser its gun's share of it, quantised.
    const double level = std::min(1.0, white * inv_e1 / lit);
    const double per_gun = level * gun_to_level;
    // Levels are >= 0: truncating x + 0.5 rounds (and needs no floor, which the baseline x86-64
    // instruction set lacks).
    const auto nearest = [](double v) {
      return static_cast<double>(static_cast<std::int64_t>(v + 0.5));
    };
    const double qr = nearest(per_gun * w.gun[0]);
    const double qg = nearest(per_gun * w.gun[1]);
    const double qb = nearest(per_gun * w.gun[2]);
    const double qi = nearest(level * max);
    const DacPoint p{x,
                     y,
                     static_cast<std::uint16_t>(qr * to16 + 0.5),
                     static_cast<std::uint16_t>(qg * to16 + 0.5),
                     static_cast<std::uint16_t>(qb * to16 + 0.5),
                     static_cast<std::uint16_t>(qi * to16 + 0.5)};
    run(k, lit, p);
    k += lit;
    rep.lit_points += lit;
    ++rep.lights;
    const double delivered =
        delivered_per_level * lit * (weights_[0] * qr + weights_[1] * qg + weights_[2] * qb);
    rep.energy_lx += delivered;
    if (std::abs(delivered - energy) > worst_abs * energy) {
      rep.worst_energy_error = delivered / energy - 1.0;
      worst_abs = std::abs(rep.worst_energy_error);
      rep.worst_point = static_cast<std::uint32_t>(j);
    }
  }
  rep.pad_points = total - k;
  std::fill(o + k, o + total, DacPoint{});
  out.resize(total);
  rep.field_s = static_cast<double>(total) / dac_.point_rate_pps;
  // The lasers light delay_points after they are driven: each point's drive goes out that many
  // points earlier, around the field (it is drawn again and again).
  const std::size_t d = std::min<std::size_t>(delay_points_, total);
  if (d > 0) {
    struct Drive {
      std::uint16_t r, g, b, i;
    };
    std::array<Drive, kMaxDelayPoints> head;
    for (std::size_t n = 0; n < d; ++n) head[n] = {o[n].r, o[n].g, o[n].b, o[n].i};
    for (std::size_t n = 0; n + d < total; ++n) {
      o[n].r = o[n + d].r, o[n].g = o[n + d].g, o[n].b = o[n + d].b, o[n].i = o[n + d].i;
    }
    for (std::size_t n = 0; n < d; ++n) {
      DacPoint& p = o[total - d + n];
      p.r = head[n].r, p.g = head[n].g, p.b = head[n].b, p.i = head[n].i;
    }
  }
  return rep;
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
