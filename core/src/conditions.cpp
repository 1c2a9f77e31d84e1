#include "caligo/core/conditions.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace caligo {

Lux Conditions::ambient_illuminance() const {
  if (sky) return sky->ambient_illuminance;
  return background_model_or_default(background_model).ambient_for(background);
}

FrameConditions Conditions::frame(const EyePoint& eye, const LightStepTable& table) const {
  FrameConditions f;
  f.sigma = extinction.sigma;
  f.threshold = extinction.threshold;
  f.light_steps = light_steps;
  f.step_table = table;
  f.eye = eye;
  f.time_s = time_s;
  f.fog = fog;
  f.fog_ground_up_m = ground_up_m;
  f.coalesce_rad = coalesce_rad;
  return f;
}

std::string_view to_string(VisibilityMode m) {
  return m == VisibilityMode::rvr ? "rvr" : "flight";
}

VisibilityMode parse_visibility_mode(std::string_view text) {
  if (text == "rvr") return VisibilityMode::rvr;
  if (text == "flight") return VisibilityMode::flight;
  throw std::invalid_argument("visibility mode must be rvr or flight, not '" + std::string(text) +
                              "'");
}

double coalesced_lights(Metres distance, Radians element, Metres spacing, double glide_path_deg) {
  const double d = distance.value(), s = spacing.value(), element_rad = element.value();
  if (!(d > 0.0) || !(s > 0.0) || !(element_rad >= 0.0) || !std::isfinite(d) || !std::isfinite(s) ||
      !std::isfinite(element_rad) || !(glide_path_deg > 0.0) || !(glide_path_deg < 90.0)) {
    throw std::invalid_argument(
        "coalesced lights: distance, spacing > 0, element >= 0, 0 < γ < 90");
  }
  return std::max(1.0, element_rad * d / (std::tan(glide_path_deg * kDeg) * s));
}

namespace {

Conditions resolve_homogeneous(const Scene& scene, const ThresholdModel& threshold,
                               const ConditionInputs& in);

}  // namespace

Conditions resolve_conditions(const Scene& scene, const ThresholdModel& threshold,
                              const ConditionInputs& in) {
  Conditions c = resolve_homogeneous(scene, threshold, in);
  if (!in.fog) return c;
  if (!(in.instrument_height.value() >= 0.0) || !std::isfinite(in.instrument_height.value())) {
    throw FogError("fog: the instrument's height must be finite and >= 0 m");
  }
  FogProfile shape = *in.fog;
  shape.fog_sigma = PerMetre(std::max(shape.air_sigma.value(), 1e-300));  // checked below
  try {
    shape.validate();
  } catch (const std::invalid_argument& e) {
    throw FogError(e.what());
  }
  if (shape.air_sigma.value() > c.extinction.sigma.value()) {
    throw std::domain_error("fog: the air above the layer (sigma " +
                            std::to_string(shape.air_sigma.value()) +
                            " /m) is thicker than the fog the RVR gives at the instrument (sigma " +
                            std::to_string(c.extinction.sigma.value()) + " /m)");
  }
  try {
    c.fog = fog_for_instrument(shape, c.extinction.sigma, in.instrument_height);
  } catch (const std::invalid_argument& e) {
    throw std::domain_error(e.what());
  }
  c.ground_up_m = scene.runway_ends.empty() ? 0.0 : scene.runway_ends[c.runway_end].elevation_m;
  return c;
}

namespace {

Conditions resolve_homogeneous(const Scene& scene, const ThresholdModel& threshold,
                               const ConditionInputs& in) {
  if (scene.runway_ends.empty() && !in.instrument_light) {
    throw std::invalid_argument(
        "the scene has no runway: give the instrument's light intensity explicitly");
  }
  Conditions c;
  if (!in.runway.empty()) {
    const std::optional<std::size_t> end = find_runway_end(scene, in.runway);
    if (!end) throw std::invalid_argument("the scene has no runway end '" + in.runway + "'");
    c.runway_end = *end;
  }
  c.light_steps = in.light_steps;
  c.background_model = in.sky.background_model;
  if (in.time) {
    c.time_s = in.time->unix_seconds;
    c.sky = evaluate_sky(*in.time, in.observer.value_or(scene.origin), in.sky);
    c.background = c.sky->background;
  }
  if (in.background) c.background = *in.background;
  Candela rating{0.0};
  int circuit = -1;  // the instrument's lights' circuit (the override: every circuit's step)
  if (in.instrument_light) {
    rating = *in.instrument_light;
  } else {
    const RunwayEnd& end = scene.runway_ends[c.runway_end];
    if (!end.edge_definition) {
      throw std::invalid_argument("runway end " + end.designator +
                                  " has no edge lights for the RVR instrument");
    }
    rating = scene.definitions[*end.edge_definition].intensity;
    circuit = scene.definitions[*end.edge_definition].step_group;
  }
  // The instrument sees the edge lights at their circuit's step.
  c.instrument_intensity = intensity_at_step(rating, in.light_steps.of(circuit), in.step_table);
  if (in.mor && in.visibility_mode == VisibilityMode::flight) {
    throw std::invalid_argument(
        "flight visibility is given as the visibility itself, not as a meteorological optical "
        "range");
  }
  if (in.mor) {
    // Forward: the instrument's reading in this atmosphere is the RVR; the setting's two
    // extinctions are those that reading would ask for.
    if (!(in.mor->value() > 0.0) || !std::isfinite(in.mor->value())) {
      throw std::invalid_argument("the MOR must be a positive length");
    }
    const PerMetre sigma = koschmieder_extinction(*in.mor);
    const RvrReading r =
        instrument_rvr(sigma, c.background, c.instrument_intensity, threshold, in.instrument);
    c.rvr = r.rvr;
    c.extinction.sigma = sigma;
    c.extinction.mor = *in.mor;
    c.extinction.sigma_koschmieder =
        koschmieder_extinction(r.rvr, in.instrument.contrast_threshold);
    c.extinction.sigma_allard = allard_extinction(c.instrument_intensity, r.rvr, r.threshold);
    c.extinction.governing = r.governing;
    c.extinction.threshold = r.threshold;
    return c;
  }
  c.rvr = in.rvr;
  if (in.visibility_mode == VisibilityMode::flight) {
    // The instrument's row as a pilot at V sees it: N lights in one point source.
    if (!std::isfinite(in.coalesce_arcmin) || !(in.coalesce_arcmin > 0.0) ||
        in.coalesce_arcmin > 60.0) {
      throw std::invalid_argument("the coalescing angle must lie in 0..60 arcmin");
    }
    c.visibility_mode = VisibilityMode::flight;
    c.coalesce_rad = arc_minutes(in.coalesce_arcmin).value();
    c.coalesced_lights = coalesced_lights(in.rvr, arc_minutes(in.coalesce_arcmin));
    c.extinction =
        extinction_for_rvr(in.rvr, c.background, c.instrument_intensity * c.coalesced_lights,
                           threshold, in.instrument);
    return c;
  }
  c.extinction =
      extinction_for_rvr(in.rvr, c.background, c.instrument_intensity, threshold, in.instrument);
  return c;
}

}  // namespace

}  // namespace caligo
