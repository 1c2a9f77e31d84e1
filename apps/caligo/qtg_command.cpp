// `caligo qtg vgs` and `caligo qtg features`: the FAA Part 60 visual tests on the emulated
// display (emulator/qtg.hpp, docs/qtg.md).

#include "commands.hpp"
#include "options.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "caligo/core/approach.hpp"
#include "caligo/emulator/qtg.hpp"
#include "caligo/emulator/qtg_matrix.hpp"
#include "caligo/emulator/qtg_run.hpp"
#include "caligo/emulator/report.hpp"
#include "caligo/emulator/results.hpp"
#include "caligo/raster/display.hpp"

namespace caligo::cli {
namespace {

// --matrix, --shard, --out: the matrix's cases of this shard as JSON lines (docs/qtg.md).
struct MatrixArgs {
  std::string matrix, shard = "1/1", out;
  void add(CLI::App& cmd) {
    cmd.add_option("--matrix", matrix,
                   "run a test matrix (TOML, docs/qtg.md): one JSON line per case; the axes "
                   "replace --scene, --display, --rvr/--visibility, --background/--time, --height "
                   "and --visibility-mode");
    cmd.add_option("--shard", shard, "with --matrix: run shard I of N (I/N, 1-based)")
        ->capture_default_str();
    cmd.add_option("--out", out, "with --matrix: write the JSON lines here (default: stdout)");
  }
};

// This shard's cases of the matrix as JSON lines (emulator::run_qtg_shard), progress on stderr;
// exit 1 when a case failed.
void run_matrix(const MatrixArgs& m, const std::string& test, const ConditionArgs& base,
                const std::string& aircraft = {}) {
  emulator::QtgMatrix matrix;
  try {
    matrix = emulator::load_qtg_matrix(m.matrix);
  } catch (const emulator::QtgMatrixError& e) {
    throw UsageError(std::string("--matrix: ") + e.what());
  }
  if (matrix.test != test) {
    throw UsageError("--matrix: " + m.matrix + " is a '" + matrix.test + "' matrix; run it with " +
                     "caligo qtg " + matrix.test);
  }
  emulator::Shard shard;
  try {
    shard = emulator::parse_shard(m.shard);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--shard: ") + e.what());
  }
  std::ofstream file;
  if (!m.out.empty()) {
    file.open(m.out, std::ios::binary | std::ios::trunc);
    if (!file) throw UsageError("--out: cannot write " + m.out);
  }
  std::ostream& lines = m.out.empty() ? std::cout : file;
  const bool all = emulator::run_qtg_shard(
      matrix, shard, base, aircraft, lines, [&](const emulator::QtgShardProgress& p) {
        std::fprintf(stderr, "caligo qtg %s: case %zu of %zu (%zu/%zu of shard %zu/%zu): %s\n",
                     test.c_str(), p.case_index + 1, p.cases, p.done, p.in_shard, shard.index,
                     shard.count, p.pass ? "pass" : "FAIL");
      });
  if (!lines) throw UsageError("--out: writing " + (m.out.empty() ? "stdout" : m.out) + " failed");
  if (!all) throw CheckFailed();
}

void add_vgs(CLI::App& qtg) {
  struct Args {
    ConditionArgs conditions;
    std::string aircraft, height = "100ft", display = "default", report;
    MatrixArgs matrix;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = qtg.add_subcommand(
      "vgs",
      "the visual ground segment (Part 60 App. A, Table A2A): computed from the aircraft on the "
      "glide slope and the model world, and what the emulated display shows of it in each "
      "drawing mode; exit 1 when a mode fails the tolerance");
  args->conditions.add(*cmd);
  cmd->add_option("--aircraft", args->aircraft,
                  "aircraft geometry (TOML, docs/aircraft-format.md; default: a representative "
                  "narrow-body)");
  cmd->add_option("--height", args->height, "main-wheel height above the runway (m, ft)")
      ->capture_default_str();
  cmd->add_option("--display", args->display, "display file or 'default' (as emulate)")
      ->capture_default_str();
  cmd->add_option("--report", args->report,
                  "write the side view (eye, cut-off line, glide slope, segment, lights seen) as "
                  "a self-contained HTML page");
  args->matrix.add(*cmd);
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->callback([args] {
    if (!args->matrix.matrix.empty()) {
      if (!args->report.empty()) throw UsageError("--report: with --matrix use caligo qtg merge");
      run_matrix(args->matrix, "vgs", args->conditions, args->aircraft);
      return;
    }
    const emulator::QtgCaseResult r =
        emulator::run_vgs_case(args->conditions, args->aircraft, args->height,
                               load_display_setting(args->display), true, args->report);
    if (!args->report.empty()) write_text(args->report, r.report_html, "--report");
    if (args->json) {
      print_result(r.result, true);
    } else {
      // The table a QTG page shows; every value in the JSON.
      Json brief = r.result;
      brief.erase("lights");
      print_result(brief, false);
    }
    if (!r.pass) throw CheckFailed();
  });
}

void add_features(CLI::App& qtg) {
  struct Args {
    ConditionArgs conditions;
    std::string visibility = "5sm", display = "default";
    MatrixArgs matrix;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = qtg.add_subcommand(
      "features",
      "visual feature recognition (Part 60 App. A, Table A3C item 2): each item's lights from its "
      "distance on the extended 3 deg glide slope, in each drawing mode; exit 1 when an item "
      "fails");
  args->conditions.add(*cmd);
  cmd->add_option("--visibility", args->visibility,
                  "the visibility the conditions recreate (m, km, ft, sm, nm; replaces --rvr): "
                  "the meteorological optical range, or with --visibility-mode flight the flight "
                  "visibility")
      ->capture_default_str();
  cmd->add_option("--display", args->display, "display file or 'default' (as emulate)")
      ->capture_default_str();
  args->matrix.add(*cmd);
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->callback([args] {
    if (!args->matrix.matrix.empty()) {
      run_matrix(args->matrix, "features", args->conditions);
      return;
    }
    std::vector<emulator::FeatureResult> results;
    const emulator::QtgCaseResult r = emulator::run_features_case(
        args->conditions, args->visibility, load_display_setting(args->display), &results);
    if (args->json) {
      print_result(r.result, true);
    } else {
      std::fputs(emulator::features_table_text(results, r).c_str(), stdout);
    }
    if (!r.pass) throw CheckFailed();
  });
}

void add_merge(CLI::App& qtg) {
  struct Args {
    std::vector<std::string> files;
    std::string report, out;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = qtg.add_subcommand(
      "merge",
      "join the JSON lines of a matrix's shards (caligo qtg vgs|features --matrix --shard): "
      "every case once, in order; the summary, the merged lines and the report; exit 1 when a "
      "case failed");
  cmd->add_option("files", args->files, "the shards' JSON-lines files")->required();
  cmd->add_option("--report", args->report, "write the matrix's report as an HTML page");
  cmd->add_option("--out", args->out, "write the merged lines, in case order");
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->callback([args] {
    std::vector<Json> lines;
    try {
      lines = emulator::read_qtg_shards(args->files);
    } catch (const emulator::QtgMergeError& e) {
      throw UsageError(std::string("merge: ") + e.what());
    }
    std::string merged;
    for (const Json& j : lines) merged += j.dump() + "\n";
    if (!args->out.empty()) write_text(args->out, merged, "--out");
    if (!args->report.empty()) {
      write_text(args->report, emulator::qtg_matrix_report_html(lines), "--report");
    }
    Json out = emulator::qtg_merge_summary(lines);
    if (!args->report.empty()) out["report"] = args->report;
    if (!args->out.empty()) out["out"] = args->out;
    print_result(out, args->json);
    if (!out["pass"].get<bool>()) throw CheckFailed();
  });
}

}  // namespace

void add_qtg_command(CLI::App& app) {
  auto* qtg = app.add_subcommand(
      "qtg",
      "the FAA Part 60 visual tests a qualification test guide holds, on the emulated display");
  qtg->require_subcommand(1);
  add_vgs(*qtg);
  add_features(*qtg);
  add_merge(*qtg);
}

}  // namespace caligo::cli
