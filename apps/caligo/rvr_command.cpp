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

// The instrument's options of rvr forward, inverse and table: the threshold model, the lights,
// the instrument's own options and the background B (given, or from the real sky).
struct InstrumentRun {
  setup::ThresholdSettings threshold;
  setup::LightSettings light;
  setup::InstrumentSettings instrument;
  setup::BackgroundSettings background;
  bool json = false;

  void add(CLI::App& cmd, bool required) {
    cmd.add_option("--background", background.background,
                   "background luminance B (cd/m2, nt, fL); or give --lat/--lon/--time");
    add_sky_options(cmd, background.sky);
    add_light_options(cmd, light, required);
    add_threshold_options(cmd, threshold, "--threshold", required);
    add_instrument_options(cmd, instrument);
    cmd.add_flag("--json", json, "print JSON");
  }
  // What the options give, read in this order (the first error is the one reported).
  struct Read {
    CandelaPerM2 b;
    std::optional<SkyState> sky;
    std::unique_ptr<ThresholdModel> model;
    Candela light;
  };
  [[nodiscard]] Read read(bool need_background = true) const {
    Read r{CandelaPerM2(0.0), std::nullopt, nullptr, Candela(0.0)};
    if (need_background || background.given()) {
      const setup::BackgroundSettings::Resolved b = background.resolve();
      r.b = b.background, r.sky = b.sky;
    }
    r.model = threshold.build();
    r.light = light.intensity();
    return r;
  }
};

// --- rvr threshold ------------------------------------------------------------------------------

void add_threshold(CLI::App& rvr) {
  struct Args {
    setup::ThresholdSettings threshold;
    std::string background;
    std::string size_arcmin;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = rvr.add_subcommand("threshold", "visual threshold illuminance E_t at a background");
  add_threshold_options(*cmd, args->threshold, "--model", true);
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
  struct Args : InstrumentRun {
    std::string sigma, mor, rules = "faa", runway;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = rvr.add_subcommand("forward", "what the RVR instrument reports for an atmosphere");
  auto* sigma_opt = cmd->add_option("--sigma", args->sigma, "extinction coefficient (/m, /km)");
  auto* mor_opt = cmd->add_option("--mor", args->mor, "meteorological optical range (m, km, ft)");
  sigma_opt->excludes(mor_opt);
  mor_opt->excludes(sigma_opt);
  args->add(*cmd, true);
  cmd->add_option("--rules", args->rules, "reporting rules: faa (ft), faa-legacy (ft), icao (m)")
      ->capture_default_str()
      ->check(CLI::IsMember({"faa", "faa-legacy", "icao"}));
  cmd->add_option("--runway", args->runway, "runway designator for the METAR group, e.g. 28L")
      ->check([](const std::string& s) {
        return is_runway_designator(s) ? std::string()
                                       : "'" + s + "' is not 01..36 with an optional L, C or R";
      });
  cmd->callback([args] {
    if (args->sigma.empty() == args->mor.empty()) {
      throw UsageError("give exactly one of --sigma (/m, /km) or --mor (m, km, ft)");
    }
    const PerMetre sigma = args->sigma.empty()
                               ? extinction_from_mor(parse_option("--mor", args->mor, parse_length))
                               : parse_option("--sigma", args->sigma, parse_extinction);
    const InstrumentRun::Read in = args->read();
    const RvrReading r =
        instrument_rvr(sigma, in.b, in.light, *in.model, args->instrument.options());
    Json out = rvr_reading_result(r);
    out["threshold_model"] = std::string(in.model->name());
    out["threshold_lx"] = r.threshold.value();
    out["background_cd_m2"] = in.b.value();
    out["light_cd"] = in.light.value();
    out["reported"] = reported_rvr_result(r.rvr, parse_reporting_rules(args->rules), args->runway);
    if (in.sky) out["sky"] = sky_result(*in.sky);
    print_result(out, args->json);
  });
}

// --- rvr inverse --------------------------------------------------------------------------------

void add_inverse(CLI::App& rvr) {
  struct Args : InstrumentRun {
    std::string rvr;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = rvr.add_subcommand(
      "inverse", "the extinction a simulator must render for the instrument to read an RVR");
  cmd->add_option("--rvr", args->rvr, "runway visual range to simulate (m, km, ft)")->required();
  args->add(*cmd, true);
  cmd->callback([args] {
    const Metres rvr_m = parse_option("--rvr", args->rvr, parse_length);
    const InstrumentRun::Read in = args->read();
    const ExtinctionSetting s = parse_option("--rvr", args->rvr, [&](const std::string&) {
      return extinction_for_rvr(rvr_m, in.b, in.light, *in.model, args->instrument.options());
    });
    Json out = extinction_setting_result(s);
    out["threshold_model"] = std::string(in.model->name());
    out["threshold_lx"] = s.threshold.value();
    out["rvr_m"] = rvr_m.value();
    out["background_cd_m2"] = in.b.value();
    out["light_cd"] = in.light.value();
    if (in.sky) out["sky"] = sky_result(*in.sky);
    print_result(out, args->json);
  });
}

// --- rvr table ----------------------------------------------------------------------------------

void add_table(CLI::App& rvr) {
  auto args = std::make_shared<InstrumentRun>();
  auto* cmd = rvr.add_subcommand(
      "table",
      "extinction for each approach category's minimum RVR, by day, twilight and night (or at "
      "--background, or under the sky at --lat/--lon/--time)");
  args->add(*cmd, false);
  cmd->callback([args] {
    const InstrumentRun::Read in = args->read(false);
    // The three standard lightings, or the one background given.
    std::vector<StandardLighting> lightings(kStandardLightings.begin(), kStandardLightings.end());
    if (args->background.given()) lightings = {StandardLighting{in.sky ? "sky" : "given", in.b}};
    const Json rows = rvr_table_rows(lightings, in.light, *in.model, args->instrument.options());
    const Json sky = in.sky ? sky_result(*in.sky) : Json();
    if (args->json) {
      Json out;
      out["threshold_model"] = std::string(in.model->name());
      out["light_cd"] = in.light.value();
      if (in.sky) out["sky"] = sky;
      out["rows"] = rows;
      print_result(out, true);
      return;
    }
    std::fputs(rvr_table_text(rows, in.model->name(), in.light, args->light.step, sky).c_str(),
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
