// The settings a user gives a caligo pipeline, as text with its units ("1200ft", "8cd/m2",
// "2026-12-13T16:00Z") — the command line's options, a Python call's keyword arguments, a test
// matrix's axes — and their reading into the physical values the libraries take. Every setting
// names its option as the command line spells it (`--rvr`), and a setting that cannot be read is
// a SettingError naming that option: "--rvr: '0m': a length must be greater than zero".
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "caligo/core/fog_profile.hpp"
#include "caligo/core/illumination.hpp"
#include "caligo/core/instrument.hpp"
#include "caligo/core/result.hpp"
#include "caligo/core/threshold.hpp"
#include "caligo/core/units.hpp"

namespace caligo::setup {

// A setting that cannot be taken: `option` the one at fault (as the command line spells it), the
// message naming it ("--rvr: ..." or "--within and --of go with --scene PATH:*").
class SettingError : public std::invalid_argument {
 public:
  SettingError(std::string option, const std::string& message)
      : std::invalid_argument(message), option_(std::move(option)) {}
  [[nodiscard]] const std::string& option() const { return option_; }

 private:
  std::string option_;
};

// The usual form: "OPTION: why".
[[nodiscard]] inline SettingError setting_error(const std::string& option, const std::string& why) {
  return SettingError(option, option + ": " + why);
}

// `text`, given for `option`, read with one of core's unit parsers; its failure becomes a
// SettingError naming the option.
template <class Parser>
auto read_setting(std::string_view option, const std::string& text, Parser parser) {
  try {
    return parser(text);
  } catch (const std::exception& e) {
    throw setting_error(std::string(option), e.what());
  }
}

// Writes `text` (bytes as they are) to the file `path` an option names; SettingError "OPTION:
// cannot write PATH" when it cannot be written whole.
void write_setting_file(const std::string& option, const std::string& path,
                        const std::string& text);

// --threshold (or --model), --calibration, --field-factor, --night-switch.
struct ThresholdSettings {
  std::string model = "icao";  // faa, icao, custom, blackwell
  std::string calibration;
  double field_factor = 1.0;
  std::string night_switch = "continuous";
  [[nodiscard]] std::unique_ptr<ThresholdModel> build() const;
};

// --light (the instrument's edge-light intensity at step 5) and --step (one step, or one per
// circuit: "approach=5,edge=4"; `circuit_steps` in a pipeline, `step` in the rvr commands).
struct LightSettings {
  std::string light;  // empty: the scene's own edge lights for the instrument
  int step = 5;
  std::string circuit_steps = "5";
  [[nodiscard]] Candela intensity() const;  // --light at --step
};

// --koschmieder-cutoff.
struct InstrumentSettings {
  bool cutoff = false;
  [[nodiscard]] InstrumentOptions options() const;
};

// --lat, --lon, --time and the sky's options.
struct SkySettings {
  std::string lat, lon, time;
  std::string elevation = "0m";
  std::string pressure = "1013.25hPa";
  std::string temperature = "15C";
  std::string sky = "clear";
  std::string background_model = "overcast-horizon";
  std::string delta_t;

  // Whether any of --lat, --lon, --time was given.
  [[nodiscard]] bool given() const { return !lat.empty() || !lon.empty() || !time.empty(); }
  // SettingError unless --lat, --lon (and --time when `need_time`) are all given.
  void require_complete(bool need_time = true) const;
  [[nodiscard]] Observer observer() const;
  [[nodiscard]] SkyOptions options() const;
  [[nodiscard]] UtcTime parse_time(const std::string& option, const std::string& text) const;
  // The sky at --time.
  [[nodiscard]] SkyState evaluate() const;
};

// The background luminance B of the rvr commands: --background, or the sky at --lat/--lon/--time
// (one of them, not both).
struct BackgroundSettings {
  std::string background;
  SkySettings sky;
  [[nodiscard]] bool given() const { return !background.empty() || sky.given(); }
  // B, with the sky it came from when it did (the caller reports it as `sky`).
  struct Resolved {
    CandelaPerM2 background;
    std::optional<SkyState> sky;
  };
  [[nodiscard]] Resolved resolve() const;
};

// --fog-top and its companions (docs/rvr-model.md, "Fog with height").
struct FogSettings {
  std::string top;  // empty: one sigma everywhere
  std::string transition = "exponential";
  std::string transition_depth = "10m";
  std::string air_visibility = "10km";
  std::string instrument_height = "2.5m";
  // The shape (fog_sigma unset) when --fog-top is given.
  [[nodiscard]] std::optional<FogProfile> shape() const;
};

// A sky evaluation in its documented keys (`caligo sky`, the conditions' `sky`).
Result sky_result(const SkyState& s);
// The same as CSV (`caligo sky --csv`): the header line, and one line an instant.
std::string sky_csv_header();
std::string sky_csv_row(const SkyState& s);

}  // namespace caligo::setup
