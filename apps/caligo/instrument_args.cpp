#include "instrument_args.hpp"

namespace caligo::cli {

void add_threshold_options(CLI::App& cmd, setup::ThresholdSettings& s,
                           const std::string& option_name, bool required,
                           const std::string& default_model) {
  s.model = default_model;
  auto* opt = cmd.add_option(option_name, s.model,
                             "visual threshold function: faa, icao, custom (needs "
                             "--calibration) or blackwell")
                  ->check(CLI::IsMember({"faa", "icao", "custom", "blackwell"}));
  if (required) {
    opt->required();
  } else {
    opt->capture_default_str();
  }
  cmd.add_option("--calibration", s.calibration,
                 "TOML calibration file of the custom threshold (docs/threshold-calibration.md)");
  cmd.add_option("--field-factor", s.field_factor,
                 "blackwell only: multiple of Blackwell's laboratory threshold (1 = laboratory)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd.add_option("--night-switch", s.night_switch,
                 "faa/icao: where the night limit takes over: 'continuous' (where the day "
                 "curve falls to it) or a background luminance below which it applies (2fL: "
                 "the FAA photometer's switch, the paper's worked example)")
      ->capture_default_str();
}

void add_light_options(CLI::App& cmd, setup::LightSettings& s, bool required,
                       const std::string& default_light, bool by_circuit) {
  s.light = default_light;
  auto* opt = cmd.add_option("--light", s.light,
                             "runway light intensity toward the observer at step 5 (cd, kcd)");
  if (required) {
    opt->required();
  } else {
    opt->capture_default_str();
  }
  if (by_circuit) {
    cmd.add_option("--step", s.circuit_steps,
                   "light step 1..5 of every circuit (5 = brightest; 100/25/5/1/0.2 %), or "
                   "per circuit: approach=5,edge=4,centreline=3,tdz=3 (the rest at 5, or at a "
                   "bare step among them)")
        ->capture_default_str();
    return;
  }
  cmd.add_option("--step", s.step, "runway light step 1..5 (5 = brightest; 100/25/5/1/0.2 %)")
      ->capture_default_str()
      ->check(CLI::Range(1, 5));
}

void add_instrument_options(CLI::App& cmd, setup::InstrumentSettings& s) {
  cmd.add_flag("--koschmieder-cutoff", s.cutoff,
               "apply the FAA rule that zeroes Koschmieder's range below 2 fL (off by default)");
}

}  // namespace caligo::cli
