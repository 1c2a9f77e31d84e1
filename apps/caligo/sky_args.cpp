#include "sky_args.hpp"

namespace caligo::cli {

void add_sky_options(CLI::App& cmd, setup::SkySettings& s, bool with_time) {
  cmd.add_option("--lat", s.lat, "observer latitude, degrees north (-90..90)");
  cmd.add_option("--lon", s.lon, "observer longitude, degrees east (-180..180)");
  if (with_time) {
    cmd.add_option("--time", s.time, "instant, ISO 8601 with Z or an offset (2026-12-13T16:30Z)");
  }
  cmd.add_option("--elevation", s.elevation, "observer elevation (m, ft)")->capture_default_str();
  cmd.add_option("--pressure", s.pressure, "air pressure for refraction (hPa, mbar; 0 = none)")
      ->capture_default_str();
  cmd.add_option("--temperature", s.temperature, "air temperature for refraction (C, K, F)")
      ->capture_default_str();
  cmd.add_option("--sky", s.sky,
                 "sky condition: clear, thin, overcast, stratus or a divisor N >= 1")
      ->capture_default_str();
  cmd.add_option("--background-model", s.background_model,
                 "background luminance from the illuminance: overcast-horizon (CIE overcast sky "
                 "at the horizon, B = 3E/7pi), uniform (CIE uniform sky, B = E/pi) or ratio:K "
                 "(B = K E, K in cd/m2 per lx)")
      ->capture_default_str();
  cmd.add_option("--delta-t", s.delta_t,
                 "TT - UT in seconds (default: Espenak & Meeus polynomials)");
}

}  // namespace caligo::cli
