// `caligo sky`: the real sky at a place and time, or a series through an interval.

#include "commands.hpp"
#include "options.hpp"

#include <cmath>
#include <cstdio>
#include <memory>

namespace caligo::cli {
namespace {

constexpr double kMaxRows = 1e6;

void print_csv_header() {
  std::printf(
      "time,sun_azimuth_deg,sun_elevation_deg,sun_illuminance_lx,moon_azimuth_deg,"
      "moon_elevation_deg,moon_phase_angle_deg,moon_illuminated_fraction,moon_illuminance_lx,"
      "ambient_illuminance_lx,background_luminance_cd_m2\n");
}

void print_csv_row(const SkyState& s) {
  const HorizontalPosition& sun = s.ephemeris.sun_horizontal;
  const HorizontalPosition& moon = s.ephemeris.moon_horizontal;
  std::printf("%s,%.6f,%.6f,%.6g,%.6f,%.6f,%.6f,%.6f,%.6g,%.6g,%.6g\n",
              format_iso8601(s.time).c_str(), sun.azimuth_deg, sun.elevation_deg,
              s.sun_illuminance.value(), moon.azimuth_deg, moon.elevation_deg,
              s.ephemeris.phase.phase_angle_deg, s.ephemeris.phase.illuminated_fraction,
              s.moon_illuminance.value(), s.ambient_illuminance.value(), s.background.value());
}

}  // namespace

void add_sky_command(CLI::App& app) {
  struct Args {
    SkyArgs sky;
    std::string from, to, step;
    bool json = false, csv = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "sky", "sun and moon position, illuminance and background luminance at a place and time");
  args->sky.add(*cmd);
  cmd->add_option("--from", args->from, "series start, ISO 8601");
  cmd->add_option("--to", args->to, "series end (inclusive), ISO 8601");
  cmd->add_option("--step", args->step, "series step (s, min, h, d), e.g. 10min");
  cmd->add_flag("--json", args->json, "print JSON (a series: an array)");
  cmd->add_flag("--csv", args->csv, "print CSV, one row per instant");
  cmd->callback([args] {
    const bool series = !args->from.empty() || !args->to.empty() || !args->step.empty();
    if (args->json && args->csv) throw UsageError("--json and --csv: choose one output format");
    if (!series) {
      if (args->sky.time.empty()) {
        throw UsageError("--time: required (or --from/--to/--step for a series)");
      }
      const SkyState s = args->sky.evaluate();
      if (args->csv) {
        print_csv_header();
        print_csv_row(s);
      } else {
        print_result(sky_json(s), args->json);
      }
      return;
    }
    if (!args->sky.time.empty()) throw UsageError("--time: not with --from/--to/--step");
    if (args->from.empty()) throw UsageError("--from: required for a series");
    if (args->to.empty()) throw UsageError("--to: required for a series");
    if (args->step.empty()) throw UsageError("--step: required for a series (e.g. 10min)");
    args->sky.require_complete(false);
    const UtcTime t0 = args->sky.parse_time("--from", args->from);
    const UtcTime t1 = args->sky.parse_time("--to", args->to);
    const double step = parse_option("--step", args->step, parse_duration_seconds);
    if (t1 < t0) throw UsageError("--to: " + args->to + " is before --from " + args->from);
    const double rows = std::floor((t1.unix_seconds - t0.unix_seconds) / step) + 1.0;
    if (rows > kMaxRows) {
      throw UsageError("--step: " + format_number(rows, 8) + " rows exceed the limit of 1e6");
    }
    const Observer observer = args->sky.observer();
    const SkyOptions options = args->sky.options();
    const auto n = static_cast<long long>(rows);
    Json all = Json::array();
    if (!args->json) print_csv_header();
    for (long long i = 0; i < n; ++i) {
      // Each instant from t0 by whole steps, so no rounding error accumulates along the series.
      const UtcTime t{t0.unix_seconds + static_cast<double>(i) * step};
      const SkyState s = evaluate_sky(t, observer, options);
      if (args->json) {
        all.push_back(sky_json(s));
      } else {
        print_csv_row(s);
      }
    }
    if (args->json) print_result(all, true);
  });
}

}  // namespace caligo::cli
