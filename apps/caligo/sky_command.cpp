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
  std::fputs(setup::sky_csv_header().c_str(), stdout);
}

void print_csv_row(const SkyState& s) {
  std::fputs(setup::sky_csv_row(s).c_str(), stdout);
}

}  // namespace

void add_sky_command(CLI::App& app) {
  struct Args {
    setup::SkySettings sky;
    std::string from, to, step;
    bool json = false, csv = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "sky", "sun and moon position, illuminance and background luminance at a place and time");
  add_sky_options(*cmd, args->sky);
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
        print_result(sky_result(s), args->json);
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
        all.push_back(sky_result(s));
      } else {
        print_csv_row(s);
      }
    }
    if (args->json) print_result(all, true);
  });
}

}  // namespace caligo::cli
