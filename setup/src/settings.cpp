#include "caligo/setup/settings.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "caligo/core/time.hpp"

namespace caligo::setup {

void write_setting_file(const std::string& option, const std::string& path,
                        const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  f.close();
  if (!f) throw setting_error(option, "cannot write " + path);
}

std::unique_ptr<ThresholdModel> ThresholdSettings::build() const {
  ThresholdOptions o;
  o.calibration_path = calibration;
  o.field_factor = field_factor;
  if (night_switch != "continuous") {
    o.night_switch = read_setting("--night-switch", night_switch, [](const std::string& t) {
      try {
        return parse_luminance(t);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string(e.what()) + ", or 'continuous'");
      }
    });
  }
  if (model == "custom" && calibration.empty()) {
    throw setting_error("--calibration", "the custom threshold model needs a calibration file");
  }
  try {
    return make_threshold_model(model, o);
  } catch (const CalibrationError& e) {
    throw setting_error("--calibration", e.what());
  }
}

Candela LightSettings::intensity() const {
  const Candela max = read_setting("--light", light, parse_intensity);
  return intensity_at_step(max, step);
}

InstrumentOptions InstrumentSettings::options() const {
  InstrumentOptions o;
  o.koschmieder_cutoff_enabled = cutoff;
  return o;
}

void SkySettings::require_complete(bool need_time) const {
  if (lat.empty()) throw setting_error("--lat", "required with --lon/--time (degrees north)");
  if (lon.empty()) throw setting_error("--lon", "required with --lat/--time (degrees east)");
  if (need_time && time.empty()) {
    throw setting_error("--time", "required with --lat/--lon (ISO 8601)");
  }
}

Observer SkySettings::observer() const {
  Observer o;
  o.latitude_deg = read_setting("--lat", lat, parse_degrees);
  if (!(std::fabs(o.latitude_deg) <= 90.0)) {
    throw setting_error("--lat", lat + " is outside -90..90 degrees");
  }
  o.longitude_deg = read_setting("--lon", lon, parse_degrees);
  if (!(std::fabs(o.longitude_deg) <= 180.0)) {
    throw setting_error("--lon", lon + " is outside -180..180 degrees");
  }
  o.elevation = read_setting("--elevation", elevation, parse_elevation);
  if (std::fabs(o.elevation.value()) > 1e5) {
    throw setting_error("--elevation", elevation + " is beyond ±100 km");
  }
  return o;
}

SkyOptions SkySettings::options() const {
  SkyOptions o;
  o.air.pressure_hpa = read_setting("--pressure", pressure, parse_pressure_hpa);
  if (o.air.pressure_hpa > 2000.0)
    throw setting_error("--pressure", pressure + " exceeds 2000 hPa");
  o.air.temperature_c = read_setting("--temperature", temperature, parse_temperature_c);
  if (o.air.temperature_c < -100.0 || o.air.temperature_c > 70.0) {
    throw setting_error("--temperature", temperature + " is outside -100..70 C");
  }
  o.sky = read_setting("--sky", sky, parse_sky_condition);
  o.background_model = read_setting("--background-model", background_model, parse_background_model);
  if (!delta_t.empty()) {
    o.delta_t_s = read_setting("--delta-t", delta_t, [](const std::string& s) {
      double v = 0.0;
      std::size_t used = 0;
      v = std::stod(s, &used);
      if (used != s.size() || !std::isfinite(v) || std::fabs(v) > 1e5) {
        throw std::invalid_argument("'" + s + "' is not a number of seconds within ±1e5");
      }
      return v;
    });
  }
  return o;
}

UtcTime SkySettings::parse_time(const std::string& option, const std::string& text) const {
  return read_setting(option, text, parse_iso8601);
}

SkyState SkySettings::evaluate() const {
  require_complete(true);
  return evaluate_sky(parse_time("--time", time), observer(), options());
}

std::optional<FogProfile> FogSettings::shape() const {
  if (top.empty()) return std::nullopt;
  FogProfile f;
  f.top = read_setting("--fog-top", top, parse_length);
  f.transition = transition == "linear" ? FogTransition::linear : FogTransition::exponential;
  f.transition_m = read_setting("--fog-transition-depth", transition_depth, parse_length);
  f.air_sigma =
      extinction_from_mor(read_setting("--fog-air-visibility", air_visibility, parse_length));
  return f;
}

Result sky_result(const SkyState& s) {
  Result out;
  out["time"] = format_iso8601(s.time, true);
  const HorizontalPosition& sun = s.ephemeris.sun_horizontal;
  const HorizontalPosition& moon = s.ephemeris.moon_horizontal;
  out["sun"] = {{"azimuth_deg", sun.azimuth_deg},
                {"elevation_deg", sun.elevation_deg},
                {"geometric_elevation_deg", sun.geometric_elevation_deg},
                {"distance_au", s.ephemeris.sun.distance_au},
                {"illuminance_lx", s.sun_illuminance.value()}};
  out["moon"] = {{"azimuth_deg", moon.azimuth_deg},
                 {"elevation_deg", moon.elevation_deg},
                 {"geometric_elevation_deg", moon.geometric_elevation_deg},
                 {"phase_angle_deg", s.ephemeris.phase.phase_angle_deg},
                 {"illuminated_fraction", s.ephemeris.phase.illuminated_fraction},
                 {"distance_km", s.ephemeris.moon.distance_km},
                 {"horizontal_parallax_deg", s.ephemeris.moon.horizontal_parallax_deg},
                 {"illuminance_lx", s.moon_illuminance.value()}};
  out["night_sky_illuminance_lx"] = s.night_sky_illuminance.value();
  out["ambient_illuminance_lx"] = s.ambient_illuminance.value();
  out["background_luminance_cd_m2"] = s.background.value();
  out["background_model"] = std::string(s.background_model);
  return out;
}

BackgroundSettings::Resolved BackgroundSettings::resolve() const {
  if (!background.empty() && sky.given()) {
    throw setting_error("--background", "give it or --lat/--lon/--time, not both");
  }
  if (background.empty() && !sky.given()) {
    throw SettingError("--background",
                       "--background is required (cd/m2, nt, fL), or --lat/--lon/--time");
  }
  if (!background.empty()) return {read_setting("--background", background, parse_luminance), {}};
  const SkyState s = sky.evaluate();
  return {s.background, s};
}

std::string sky_csv_header() {
  return "time,sun_azimuth_deg,sun_elevation_deg,sun_illuminance_lx,moon_azimuth_deg,"
         "moon_elevation_deg,moon_phase_angle_deg,moon_illuminated_fraction,moon_illuminance_lx,"
         "ambient_illuminance_lx,background_luminance_cd_m2\n";
}

std::string sky_csv_row(const SkyState& s) {
  const HorizontalPosition& sun = s.ephemeris.sun_horizontal;
  const HorizontalPosition& moon = s.ephemeris.moon_horizontal;
  char line[512];
  std::snprintf(line, sizeof line, "%s,%.6f,%.6f,%.6g,%.6f,%.6f,%.6f,%.6f,%.6g,%.6g,%.6g\n",
                format_iso8601(s.time).c_str(), sun.azimuth_deg, sun.elevation_deg,
                s.sun_illuminance.value(), moon.azimuth_deg, moon.elevation_deg,
                s.ephemeris.phase.phase_angle_deg, s.ephemeris.phase.illuminated_fraction,
                s.moon_illuminance.value(), s.ambient_illuminance.value(), s.background.value());
  return line;
}

}  // namespace caligo::setup
