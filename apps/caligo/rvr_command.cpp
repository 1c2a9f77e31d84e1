// `caligo rvr ...`: the RVR instrument model at the command line.

#include "commands.hpp"
#include "options.hpp"

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "caligo/core/approach_categories.hpp"
#include "caligo/core/atmosphere.hpp"
#include "caligo/core/instrument.hpp"
#include "caligo/core/instrument_results.hpp"
#include "caligo/core/threshold.hpp"

namespace caligo::cli {
namespace {

// The background luminance B: given directly, or from the real sky at a place and time.
struct BackgroundArgs : setup::BackgroundSettings {
  void add(CLI::App& cmd) {
    cmd.add_option("--background", background,
                   "background luminance B (cd/m2, nt, fL); or give --lat/--lon/--time");
    add_sky_options(cmd, sky);
  }
  // B, and the sky it came from (when it did) into `out["sky"]`.
  CandelaPerM2 resolve(Json& out) const {
    const Resolved r = BackgroundSettings::resolve();
    if (r.sky) out["sky"] = sky_result(*r.sky);
    return r.background;
  }
};

// --- rvr threshold ------------------------------------------------------------------------------

void add_threshold(CLI::App& rvr) {
  struct Args {
    ThresholdArgs threshold;
    std::string background;
    std::string size_arcmin;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = rvr.add_subcommand("threshold", "visual threshold illuminance E_t at a background");
  args->threshold.add(*cmd, "--model", true);
  cmd->add_option("--background", args->background,
                  "background luminance B (cd/m2, nt, fL), e.g. 8cd/m2")
      ->required();
  cmd->add_option("--size-arcmin", args->size_arcmin,
                  "angular diameter of the light (arc-minutes): adds the threshold luminance "
                  "E_t/Ω + B");
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->callback([args] {
    const auto model = args->threshold.build();
    const CandelaPerM2 b = parse_option("--background", args->background, parse_luminance);
    std::optional<double> size_arcmin;
    if (!args->size_arcmin.empty()) {
      size_arcmin = parse_positive_number("--size-arcmin", args->size_arcmin);
    }
    const Json out = threshold_result(*model, b, size_arcmin);
    print_result(out, args->json);
  });
}

// --- rvr forward --------------------------------------------------------------------------------

void add_forward(CLI::App& rvr) {
  struct Args {
    ThresholdArgs threshold;
    LightArgs light;
    InstrumentArgs instrument;
    BackgroundArgs background;
    std::string sigma, mor, rules = "faa", runway;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = rvr.add_subcommand("forward", "what the RVR instrument reports for an atmosphere");
  auto* sigma_opt = cmd->add_option("--sigma", args->sigma, "extinction coefficient (/m, /km)");
  auto* mor_opt = cmd->add_option("--mor", args->mor, "meteorological optical range (m, km, ft)");
  sigma_opt->excludes(mor_opt);
  mor_opt->excludes(sigma_opt);
  args->background.add(*cmd);
  args->light.add(*cmd, true);
  args->threshold.add(*cmd, "--threshold", true);
  args->instrument.add(*cmd);
  cmd->add_option("--rules", args->rules, "reporting rules: faa (ft), faa-legacy (ft), icao (m)")
      ->capture_default_str()
      ->check(CLI::IsMember({"faa", "faa-legacy", "icao"}));
  cmd->add_option("--runway", args->runway, "runway designator for the METAR group, e.g. 28L")
      ->check([](const std::string& s) {
        return is_runway_designator(s) ? std::string()
                                       : "'" + s + "' is not 01..36 with an optional L, C or R";
      });
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->callback([args] {
    if (args->sigma.empty() == args->mor.empty()) {
      throw UsageError("give exactly one of --sigma (/m, /km) or --mor (m, km, ft)");
    }
    const PerMetre sigma = args->sigma.empty()
                               ? extinction_from_mor(parse_option("--mor", args->mor, parse_length))
                               : parse_option("--sigma", args->sigma, parse_extinction);
    Json sky;
    const CandelaPerM2 b = args->background.resolve(sky);
    const auto model = args->threshold.build();
    const Candela light = args->light.intensity();
    const RvrReading r = instrument_rvr(sigma, b, light, *model, args->instrument.options());
    Json out = rvr_reading_result(r);
    out["threshold_model"] = std::string(model->name());
    out["threshold_lx"] = r.threshold.value();
    out["background_cd_m2"] = b.value();
    out["light_cd"] = light.value();
    out["reported"] = reported_rvr_result(r.rvr, parse_reporting_rules(args->rules), args->runway);
    if (!sky.empty()) out["sky"] = sky["sky"];
    print_result(out, args->json);
  });
}

// --- rvr inverse --------------------------------------------------------------------------------

void add_inverse(CLI::App& rvr) {
  struct Args {
    ThresholdArgs threshold;
    LightArgs light;
    InstrumentArgs instrument;
    BackgroundArgs background;
    std::string rvr;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = rvr.add_subcommand(
      "inverse", "the extinction a simulator must render for the instrument to read an RVR");
  cmd->add_option("--rvr", args->rvr, "runway visual range to simulate (m, km, ft)")->required();
  args->background.add(*cmd);
  args->light.add(*cmd, true);
  args->threshold.add(*cmd, "--threshold", true);
  args->instrument.add(*cmd);
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->callback([args] {
    const Metres rvr_m = parse_option("--rvr", args->rvr, parse_length);
    Json sky;
    const CandelaPerM2 b = args->background.resolve(sky);
    const auto model = args->threshold.build();
    const Candela light = args->light.intensity();
    ExtinctionSetting s;
    try {
      s = extinction_for_rvr(rvr_m, b, light, *model, args->instrument.options());
    } catch (const std::domain_error& e) {
      throw UsageError(std::string("--rvr: ") + e.what());
    }
    Json out = extinction_setting_result(s);
    out["threshold_model"] = std::string(model->name());
    out["threshold_lx"] = s.threshold.value();
    out["rvr_m"] = rvr_m.value();
    out["background_cd_m2"] = b.value();
    out["light_cd"] = light.value();
    if (!sky.empty()) out["sky"] = sky["sky"];
    print_result(out, args->json);
  });
}

// --- rvr table ----------------------------------------------------------------------------------

void add_table(CLI::App& rvr) {
  struct Args {
    ThresholdArgs threshold;
    LightArgs light;
    InstrumentArgs instrument;
    BackgroundArgs background;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = rvr.add_subcommand(
      "table",
      "extinction for each approach category's minimum RVR, by day, twilight and night (or at "
      "--background, or under the sky at --lat/--lon/--time)");
  args->threshold.add(*cmd, "--threshold", false);
  args->light.add(*cmd, false);
  args->instrument.add(*cmd);
  args->background.add(*cmd);
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->callback([args] {
    const auto model = args->threshold.build();
    const Candela light = args->light.intensity();
    // The three standard lightings, or the one background given.
    std::vector<StandardLighting> lightings(kStandardLightings.begin(), kStandardLightings.end());
    Json sky;
    if (args->background.given()) {
      const CandelaPerM2 b = args->background.resolve(sky);
      lightings = {StandardLighting{sky.empty() ? "given" : "sky", b}};
    }
    const Json rows = rvr_table_rows(lightings, light, *model, args->instrument.options());
    if (args->json) {
      Json out;
      out["threshold_model"] = std::string(model->name());
      out["light_cd"] = light.value();
      if (!sky.empty()) out["sky"] = sky["sky"];
      out["rows"] = rows;
      print_result(out, true);
      return;
    }
    std::fputs(rvr_table_text(rows, model->name(), light, args->light.step,
                              sky.empty() ? Json() : sky["sky"])
                   .c_str(),
               stdout);
  });
}

}  // namespace

void add_rvr_command(CLI::App& app) {
  auto* rvr = app.add_subcommand("rvr", "the RVR instrument model: thresholds, forward, inverse");
  rvr->require_subcommand(1);
  add_threshold(*rvr);
  add_forward(*rvr);
  add_inverse(*rvr);
  add_table(*rvr);
}

}  // namespace caligo::cli
