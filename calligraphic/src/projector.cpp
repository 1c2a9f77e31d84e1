#include "caligo/calligraphic/projector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "caligo/core/toml_reader.hpp"
#include "caligo/core/units.hpp"
#include "tables.hpp"

namespace caligo::calligraphic {
namespace {

std::vector<double> default_levels() {
  std::vector<double> v;
  for (int j = 0; j < 16; ++j) v.push_back(0.001 + 0.999 * std::pow(j / 15.0, 2.5));
  return v;
}

}  // namespace

double StepResponse::residual(double t_s) const {
  if (overshoot == 0.0) return 0.0;
  return overshoot * std::exp(-t_s / decay_s) * std::cos(2.0 * kPi * ring_hz * t_s);
}

void CalligraphicProjector::validate() const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(field_budget_s) || field_budget_s > 0.1) {
    throw ProjectorError("projector: field_budget_s must lie in (0, 0.1] s");
  }
  if (!std::isfinite(settle_s) || settle_s < 0.0 || settle_s > 1e-3) {
    throw ProjectorError("projector: settle_s must lie in 0..1e-3 s");
  }
  const StepResponse& r = step_response;
  if (!std::isfinite(r.overshoot) || r.overshoot < 0.0 || r.overshoot > 1.0 ||
      !std::isfinite(r.ring_hz) || r.ring_hz < 0.0 || r.ring_hz > 1e9 ||
      !std::isfinite(r.decay_s) || r.decay_s < 0.0 || r.decay_s > 1e-3 ||
      (r.overshoot > 0.0 && !(r.decay_s > 0.0))) {
    throw ProjectorError(
        "projector: step_response needs overshoot 0..1, ring_hz 0..1e9 and decay_s 0..1e-3 s "
        "(> 0 with an overshoot)");
  }
  check_rising(slew, "slew");
  if (slew.front().first != 0.0 || slew.front().second < 0.0) {
    throw ProjectorError("projector: slew must start at distance 0");
  }
  if (!positive(dwell_quantum_s) || !positive(dwell_min_s) || !positive(dwell_max_s) ||
      dwell_min_s < dwell_quantum_s || dwell_max_s < dwell_min_s ||
      dwell_max_s / dwell_quantum_s > 1e7) {
    throw ProjectorError(
        "projector: need 0 < dwell_quantum_s <= dwell_min_s <= dwell_max_s, at most 1e7 quanta");
  }
  if (std::ceil(dwell_min_s / dwell_quantum_s - 1e-9) >
      std::floor(dwell_max_s / dwell_quantum_s + 1e-9)) {
    throw ProjectorError(
        "projector: no whole number of dwell quanta lies between dwell_min_s and dwell_max_s");
  }
  if (current_levels.empty() || current_levels.size() > 256) {
    throw ProjectorError("projector: current_levels must hold 1..256 levels");
  }
  for (std::size_t i = 0; i < current_levels.size(); ++i) {
    if (!positive(current_levels[i]) || current_levels[i] > 1.0 ||
        (i > 0 && !(current_levels[i] > current_levels[i - 1]))) {
      throw ProjectorError("projector: current_levels must rise strictly within (0, 1]");
    }
  }
  check_rising(spot, "spot");
  if (max_points < 1 || max_points > 1000000) {
    throw ProjectorError("projector: max_points must lie in 1..1000000");
  }
  if (!positive(illuminance_lx_per_current_second)) {
    throw ProjectorError("projector: illuminance_lx_per_current_second must be > 0");
  }
  if (!positive(scale_x) || !positive(scale_y) || !std::isfinite(offset_x) ||
      !std::isfinite(offset_y) || !std::isfinite(k1) || !std::isfinite(k2)) {
    throw ProjectorError("projector: deflection scale must be > 0, offsets and k finite");
  }
  if (primaries) {
    try {
      primaries->validate();
    } catch (const std::invalid_argument& e) {
      throw ProjectorError(std::string("projector: primaries: ") + e.what());
    }
  }
  const double span = max_energy() / min_energy();
  if (!(span < encoding().max_energy() / encoding().lsb())) {
    throw ProjectorError("projector: energy range exceeds what the intensity code carries");
  }
}

std::array<double, 3> CalligraphicProjector::gun_luminance() const {
  if (!primaries) return {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0};
  const glm::dvec3 w = ColourSpace::of(*primaries).luminance_weights;
  return {w.x, w.y, w.z};
}

BeamColour CalligraphicProjector::colour_of(Chromaticity c) const {
  BeamColour out;
  if (!primaries) {
    out.in_gamut = c == kD65;
    return out;
  }
  out.drawn = true;
  const ColourSpace space = ColourSpace::of(*primaries);
  const GamutMapped m = map_into_gamut(space, c);
  out.in_gamut = m.in_gamut;
  const double top = std::max({m.rgb_per_y.x, m.rgb_per_y.y, m.rgb_per_y.z});
  for (int k = 0; k < 3; ++k) {
    out.gun[static_cast<std::size_t>(k)] = static_cast<std::uint16_t>(
        std::lround(std::clamp(m.rgb_per_y[k] / top, 0.0, 1.0) * protocol::kFullGun));
  }
  const glm::dvec3 w = space.luminance_weights;
  out.share = protocol::beam_share(out.gun, {w.x, w.y, w.z});
  // What the guns make, to their 16 bits: the emulator's beam shows exactly this.
  out.shown = guns_colour(space, out.gun);
  return out;
}

Chromaticity guns_colour(const ColourSpace& guns, const std::array<std::uint16_t, 3>& gun) {
  constexpr double kFull = protocol::kFullGun;
  const glm::dvec3 drive{gun[0] / kFull, gun[1] / kFull, gun[2] / kFull};
  return chromaticity_of(guns.rgb_to_xyz * drive);
}

double CalligraphicProjector::slew_time(double distance) const {
  return interpolate(slew, std::max(0.0, distance));
}

std::optional<Deflection> CalligraphicProjector::deflect(double nx, double ny) const {
  const double r2 = nx * nx + ny * ny;
  const double radial = 1.0 + k1 * r2 + k2 * r2 * r2;
  const Deflection d{offset_x + scale_x * nx * radial, offset_y + scale_y * ny * radial};
  if (!(std::fabs(d.x) <= 1.0 && std::fabs(d.y) <= 1.0)) return std::nullopt;
  return d;
}

double CalligraphicProjector::spot_fwhm_arcmin(double current) const {
  return interpolate(spot, std::clamp(current, spot.front().first, spot.back().first));
}

double CalligraphicProjector::energy(const BeamSetting& s) const {
  return illuminance_lx_per_current_second * current_levels.at(s.current_level) * dwell_s(s);
}

double CalligraphicProjector::min_energy() const {
  const double q = std::ceil(dwell_min_s / dwell_quantum_s - 1e-9);
  return illuminance_lx_per_current_second * current_levels.front() * q * dwell_quantum_s;
}

double CalligraphicProjector::max_energy() const {
  const double q = std::floor(dwell_max_s / dwell_quantum_s + 1e-9);
  return illuminance_lx_per_current_second * current_levels.back() * q * dwell_quantum_s;
}

BeamSetting CalligraphicProjector::realize(double e) const {
  const auto q_min = static_cast<std::uint32_t>(std::ceil(dwell_min_s / dwell_quantum_s - 1e-9));
  const auto q_max = static_cast<std::uint32_t>(std::floor(dwell_max_s / dwell_quantum_s + 1e-9));
  const protocol::DwellSetting s = protocol::realize_energy(
      e, current_levels, illuminance_lx_per_current_second, dwell_quantum_s, q_min, q_max);
  return {s.current_level, s.quanta};
}

std::optional<CalligraphicProjector> parse_projector(std::string_view text,
                                                     const std::string& source) {
  const Reader in(source);
  const toml::table doc = in.parse(text);
  const toml::table* c = in.optional_table(doc, "calligraphic");
  if (c == nullptr) return std::nullopt;
  in.refuse_unknown_keys(
      *c, {"field_budget_s", "settle_s", "slew", "dwell_quantum_s", "dwell_min_s", "dwell_max_s",
           "current_levels", "spot", "max_points", "illuminance_lx_per_current_second",
           "deflection", "primaries", "step_response"});
  CalligraphicProjector p;
  p.name = in.optional_string(doc, "name").value_or(source);
  p.field_budget_s = in.number_in(*c, "field_budget_s", 1e-6, 0.1, p.field_budget_s);
  p.settle_s = in.number_in(*c, "settle_s", 0.0, 1e-3, p.settle_s);
  p.slew = pairs(in, *c, "slew", p.slew);
  p.dwell_quantum_s = in.number_in(*c, "dwell_quantum_s", 1e-12, 1e-3, p.dwell_quantum_s);
  p.dwell_min_s = in.number_in(*c, "dwell_min_s", 1e-12, 1e-2, p.dwell_min_s);
  p.dwell_max_s = in.number_in(*c, "dwell_max_s", 1e-12, 1e-1, p.dwell_max_s);
  p.current_levels = default_levels();
  if (const toml::node* node = c->get("current_levels")) {
    const toml::array* a = node->as_array();
    if (a == nullptr) in.fail(*node, "current_levels", "must be an array of numbers");
    p.current_levels.clear();
    for (const toml::node& v : *a) {
      if (!v.value<double>()) in.fail(*node, "current_levels", "must be an array of numbers");
      p.current_levels.push_back(*v.value<double>());
    }
  }
  p.spot = pairs(in, *c, "spot", p.spot);
  p.max_points = static_cast<int>(in.number_in(*c, "max_points", 1, 1e6, p.max_points));
  p.illuminance_lx_per_current_second = in.number_in(*c, "illuminance_lx_per_current_second", 1e-12,
                                                     1e12, p.illuminance_lx_per_current_second);
  if (const toml::table* d = in.optional_table(*c, "deflection")) {
    in.refuse_unknown_keys(*d, {"scale", "offset", "radial"});
    const auto two = [&](std::string_view key, double& a, double& b) {
      const toml::node* node = d->get(key);
      if (node == nullptr) return;
      const toml::array* arr = node->as_array();
      if (arr == nullptr || arr->size() != 2 || !arr->get(0)->value<double>() ||
          !arr->get(1)->value<double>()) {
        in.fail(*node, key, "must be [a, b] with two numbers");
      }
      a = *arr->get(0)->value<double>(), b = *arr->get(1)->value<double>();
    };
    two("scale", p.scale_x, p.scale_y);
    two("offset", p.offset_x, p.offset_y);
    two("radial", p.k1, p.k2);
  }
  if (const toml::table* r = in.optional_table(*c, "step_response")) {
    in.refuse_unknown_keys(*r, {"overshoot", "ring_hz", "decay_s"});
    p.step_response.overshoot = in.number_in(*r, "overshoot", 0.0, 1.0, 0.0);
    p.step_response.ring_hz = in.number_in(*r, "ring_hz", 0.0, 1e9, 0.0);
    p.step_response.decay_s = in.number_in(*r, "decay_s", 0.0, 1e-3, 0.0);
  }
  p.primaries = in.optional_primaries(*c, "primaries", Primaries{});
  try {
    p.validate();
  } catch (const ProjectorError& e) {
    throw ProjectorError(in.where(*c, "calligraphic") + ": " + e.what());
  }
  return p;
}

std::string_view default_projector_toml() {
  return R"(# caligo's embedded default calligraphic projector (the [calligraphic] table of a display file).
format = "caligo.display"
version = 1
name = "caligo default: calligraphic projector, 2.5 ms field"

[calligraphic]
field_budget_s = 2.5e-3
settle_s = 1.5e-6
slew = [[0.0, 0.0], [0.02, 2.0e-6], [0.1, 4.5e-6], [0.5, 10.0e-6], [2.0, 22.0e-6], [2.83, 28.0e-6]]
dwell_quantum_s = 10e-9
dwell_min_s = 0.2e-6
dwell_max_s = 20e-6
# 0.001 + 0.999 (j / 15)^2.5, j = 0..15: the amplifier's 16 levels through its gamma
current_levels = [0.001, 0.00215, 0.00749, 0.01887, 0.03768, 0.06509, 0.10209, 0.14962,
                  0.20852, 0.27958, 0.36352, 0.46106, 0.57286, 0.69955, 0.84173, 1.0]
spot = [[0.001, 1.0], [0.1, 1.4], [1.0, 2.5]]
max_points = 4000
illuminance_lx_per_current_second = 1000
deflection = { scale = [1.0, 1.0], offset = [0.0, 0.0], radial = [0.0, 0.0] }
)";
}

CalligraphicProjector default_projector() {
  return *parse_projector(default_projector_toml(), "<default projector>");
}

}  // namespace caligo::calligraphic
