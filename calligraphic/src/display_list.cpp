#include "caligo/calligraphic/display_list.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace caligo::calligraphic {

DisplayListBuilder::DisplayListBuilder(const CalligraphicProjector& projector,
                                       const ThresholdModel& threshold, double knee,
                                       std::span<const Chromaticity> colours)
    : projector_(projector),
      threshold_(threshold),
      encoding_(projector.encoding()),
      knee_(knee),
      orderer_(projector),
      white_(projector.colour_of(kD65)) {
  projector.validate();
  colours_.reserve(colours.size());
  for (const Chromaticity c : colours) colours_.push_back(projector.colour_of(c));
}

const BeamColour& DisplayListBuilder::colour(std::uint32_t definition) const {
  return definition < colours_.size() ? colours_[definition] : white_;
}

DisplayListBuilder::Target DisplayListBuilder::target(double v, CandelaPerM2 background,
                                                      const BeamColour& colour) const {
  if (!std::isfinite(v) || v < 0.0) {
    throw std::invalid_argument("calligraphic: visibility ratio must be finite and >= 0");
  }
  Target t;
  t.display_threshold_lx = threshold_.threshold(background).value();
  // The guns pass the share s of the beam: the ceiling is s E_max, the dwell the one for E / s
  // (the firmware's rule, firmware/beam_sequencer.hpp).
  t.ceiling = colour.share * projector_.max_energy() / t.display_threshold_lx;
  t.display_visibility = threshold_keeping_map(v, t.ceiling, knee_);
  t.clipped = t.ceiling < v;
  t.target_lx = t.display_visibility * t.display_threshold_lx;
  t.code = encoding_.encode(t.target_lx);
  t.beam = projector_.realize(encoding_.energy(t.code) / colour.share);
  t.delivered_lx = projector_.energy(t.beam) * colour.share;
  return t;
}

namespace {

// Every light inside the deflection range, with its target (those outside are shed to raster,
// counted in `field`).
std::vector<FieldPoint> candidates(const DisplayListBuilder& builder,
                                   const CalligraphicProjector& projector, const Channel& channel,
                                   std::span<const ScheduledLight> lights,
                                   std::span<const double> background, Field& field) {
  std::vector<FieldPoint> cand;
  cand.reserve(lights.size());
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const ScheduledLight& l = lights[i];
    if (!std::isfinite(l.screen_x_px) || !std::isfinite(l.screen_y_px) ||
        !std::isfinite(background[i]) || !(background[i] > 0.0)) {
      throw std::invalid_argument("calligraphic: light " + std::to_string(l.id) +
                                  " has a non-finite position or a background not > 0");
    }
    const double nx = 2.0 * l.screen_x_px / channel.width_px - 1.0;
    const double ny = 1.0 - 2.0 * l.screen_y_px / channel.height_px;
    const std::optional<Deflection> d = projector.deflect(nx, ny);
    if (!d) {
      field.shed_to_raster.push_back(l.id);
      ++field.outside_deflection;
      continue;
    }
    const BeamColour& c = builder.colour(l.definition);
    const DisplayListBuilder::Target t =
        builder.target(l.visibility_ratio, CandelaPerM2(background[i]), c);
    FieldPoint p;
    p.colour = c;
    p.light_id = l.id;
    p.deflection = *d;
    p.dac_x = static_cast<std::int16_t>(std::lround(d->x * 32767.0));
    p.dac_y = static_cast<std::int16_t>(std::lround(d->y * 32767.0));
    p.code = t.code;
    p.beam = t.beam;
    p.visibility = l.visibility_ratio;
    p.display_visibility = t.display_visibility;
    p.target_lx = t.target_lx;
    p.delivered_lx = t.delivered_lx;
    p.clipped = t.clipped;
    cand.push_back(p);
  }

  return cand;
}

// The beam order's seed: the previous field's order where it had these lights, the new lights
// after them (none without a previous field).
std::vector<std::uint32_t> order_seed(const std::vector<FieldPoint>& cand, const Field* previous) {
  std::vector<std::uint32_t> seed;
  if (previous != nullptr && !cand.empty()) {
    std::unordered_map<std::uint32_t, std::uint32_t> index;
    for (std::size_t i = 0; i < cand.size(); ++i) {
      index.emplace(cand[i].light_id, static_cast<std::uint32_t>(i));
    }
    std::vector<char> used(cand.size(), 0);
    for (const FieldPoint& p : previous->points) {
      const auto it = index.find(p.light_id);
      if (it != index.end() && !used[it->second]) seed.push_back(it->second), used[it->second] = 1;
    }
    for (std::size_t i = 0; i < cand.size(); ++i) {
      if (!used[i]) seed.push_back(static_cast<std::uint32_t>(i));
    }
  }
  return seed;
}

// The field in `order` fitted to the projector's time budget and point limit: timed park to park
// as a linked list, so that shedding a point is a local update; the least significant shed first
// (lowest V, then the highest id), until the field, timed afresh, fits.
void fit_budget(const CalligraphicProjector& projector, const std::vector<FieldPoint>& cand,
                const OrderingResult& ord, Field& field) {
  // Timing, park to park, as a linked list so that shedding is a local update.
  const std::size_t n = ord.order.size();
  const auto slew = [&](int a, int b) {  // -1 is the park position
    const Deflection pa = a < 0 ? Deflection{} : cand[ord.order[a]].deflection;
    const Deflection pb = b < 0 ? Deflection{} : cand[ord.order[b]].deflection;
    return projector.slew_time(std::hypot(pa.x - pb.x, pa.y - pb.y));
  };
  std::vector<int> prev(n), next(n);
  double used = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    prev[k] = static_cast<int>(k) - 1;
    next[k] = k + 1 < n ? static_cast<int>(k) + 1 : -1;
    used += slew(prev[k], static_cast<int>(k)) + projector.settle_s +
            projector.dwell_s(cand[ord.order[k]].beam);
  }
  if (n > 0) used += slew(static_cast<int>(n) - 1, -1);
  std::vector<char> kept(n, 1);
  int count = static_cast<int>(n);
  // Least significant first: lowest V, then the highest id (a fixed order).
  std::vector<std::size_t> by_significance(n);
  std::iota(by_significance.begin(), by_significance.end(), 0);
  std::sort(by_significance.begin(), by_significance.end(), [&](std::size_t a, std::size_t b) {
    const FieldPoint& pa = cand[ord.order[a]];
    const FieldPoint& pb = cand[ord.order[b]];
    if (pa.visibility != pb.visibility) return pa.visibility < pb.visibility;
    return pa.light_id > pb.light_id;
  });
  const auto shed = [&](std::size_t k) {
    const int a = prev[k], b = next[k];
    used -= slew(a, static_cast<int>(k)) + slew(static_cast<int>(k), b) - slew(a, b) +
            projector.settle_s + projector.dwell_s(cand[ord.order[k]].beam);
    if (a >= 0) next[a] = b;
    if (b >= 0) prev[b] = a;
    kept[k] = 0;
    --count;
    field.shed_to_raster.push_back(cand[ord.order[k]].light_id);
  };
  // The field from the kept points, in order, timed afresh.
  const auto assemble = [&] {
    field.points.clear();
    field.slew_s = field.settle_s = field.dwell_s = 0.0;
    field.clipped = 0;
    field.min_code = field.max_code = 0;
    int last = -1;
    for (std::size_t k = 0; k < n; ++k) {
      if (!kept[k]) continue;
      FieldPoint p = cand[ord.order[k]];
      p.slew_s = slew(last, static_cast<int>(k));
      field.slew_s += p.slew_s;
      field.settle_s += projector.settle_s;
      field.dwell_s += projector.dwell_s(p.beam);
      if (p.clipped) ++field.clipped;
      field.min_code = field.points.empty() ? p.code : std::min(field.min_code, p.code);
      field.max_code = std::max(field.max_code, p.code);
      field.points.push_back(p);
      last = static_cast<int>(k);
    }
    if (!field.points.empty()) field.slew_s += slew(last, -1);
    field.used_s = field.slew_s + field.settle_s + field.dwell_s;
  };
  std::size_t s = 0;
  for (;;) {
    for (; s < n && (used > field.budget_s || count > projector.max_points); ++s) {
      shed(by_significance[s]);
    }
    assemble();
    // The running figure and the fresh sum may differ in the last bits: the fresh one decides.
    if ((field.used_s <= field.budget_s && count <= projector.max_points) || s >= n) break;
    used = field.used_s;
  }
}

}  // namespace

Field DisplayListBuilder::build(const Channel& channel, std::span<const ScheduledLight> lights,
                                std::span<const double> background, const Field* previous) const {
  channel.validate();
  if (background.size() != lights.size()) {
    throw std::invalid_argument("calligraphic: one background per light");
  }
  Field field;
  field.budget_s = projector_.field_budget_s;
  const std::vector<FieldPoint> cand =
      candidates(*this, projector_, channel, lights, background, field);
  // The order, seeded by the previous field's where it had these lights.
  std::vector<Deflection> where(cand.size());
  std::vector<std::uint32_t> ids(cand.size());
  for (std::size_t i = 0; i < cand.size(); ++i)
    where[i] = cand[i].deflection, ids[i] = cand[i].light_id;
  const OrderingResult ord = orderer_.order(where, order_seed(cand, previous), ids);
  field.improving_moves = ord.improving_moves;
  fit_budget(projector_, cand, ord, field);
  return field;
}

}  // namespace caligo::calligraphic
