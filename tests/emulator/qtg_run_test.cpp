// The QTG matrix runner and merge (emulator/qtg_run.hpp): a matrix in shards merged is the one
// run byte for byte; a missing, a repeated and a foreign case are refused, naming them; a case
// whose settings cannot be taken names --matrix, the case and its parameters.
#include "caligo/emulator/qtg_run.hpp"

#include "caligo/emulator/demo.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace caligo::emulator {
namespace {

const std::string kData = CALIGO_TEST_DATA_DIR;

QtgMatrix small_matrix(const std::string& rvrs = R"("600ft", "1200ft", "1600ft")") {
  return parse_qtg_matrix(
      "format = \"caligo.qtg-matrix\"\nversion = 1\ntest = \"vgs\"\n[axes]\n"
      "display = [\"" +
          kData + "/small_hybrid.toml\"]\nrvr = [" + rvrs + "]\nheight = [\"100ft\", \"200ft\"]\n",
      "m.toml");
}

std::string run_shard(const QtgMatrix& m, std::size_t index, std::size_t count) {
  std::ostringstream lines;
  (void)run_qtg_shard(m, Shard{index, count}, setup::ConditionSettings{}, "", lines);
  return lines.str();
}

// The shard's lines in a file of their own, for read_qtg_shards.
std::string file_of(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("caligo_qtg_run_" + name);
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

std::string merge_error(const std::vector<std::string>& files) {
  try {
    (void)read_qtg_shards(files);
  } catch (const QtgMergeError& e) {
    return e.what();
  }
  return "merged";
}

TEST(QtgShards, MergedInAnyOrderAreTheOneRunByteForByte) {
  const QtgMatrix m = small_matrix();
  ASSERT_EQ(m.size(), 6u);
  const std::string one = run_shard(m, 1, 1);
  const std::string a = file_of("a", run_shard(m, 1, 3)), b = file_of("b", run_shard(m, 2, 3)),
                    c = file_of("c", run_shard(m, 3, 3));
  const std::vector<Result> merged = read_qtg_shards({c, a, b});
  std::string joined;
  for (const Result& j : merged) joined += j.dump() + "\n";
  EXPECT_EQ(joined, one);
  // Shard I of N runs the cases k with k mod N = I - 1 (docs/qtg.md).
  std::istringstream first(run_shard(m, 2, 3));
  std::string line;
  std::vector<std::size_t> cases;
  while (std::getline(first, line)) cases.push_back(Result::parse(line)["case"].get<std::size_t>());
  EXPECT_EQ(cases, (std::vector<std::size_t>{1, 4}));
  const Result summary = qtg_merge_summary(merged);
  EXPECT_EQ(summary["cases"], 6);
  EXPECT_EQ(summary["passed"].get<std::size_t>() + summary["failed"].get<std::size_t>(), 6u);
  EXPECT_NE(qtg_matrix_report_html(merged).find("<th>VGS near (m)</th>"), std::string::npos);
}

TEST(QtgShards, AMissingARepeatedAndAForeignCaseAreNamed) {
  const QtgMatrix m = small_matrix();
  const std::string a = file_of("ma", run_shard(m, 1, 3)), b = file_of("mb", run_shard(m, 2, 3));
  EXPECT_EQ(merge_error({a, b}), "2 of 6 cases missing (2, 5): a shard not run or not given");
  EXPECT_EQ(merge_error({a, b, a}), "case 0 appears twice");
  // Another matrix (another RVR axis: another fingerprint) is not merged into this one.
  const std::string other =
      file_of("mo", run_shard(small_matrix(R"("600ft", "1200ft", "1500ft")"), 3, 3));
  EXPECT_NE(merge_error({a, b, other}).find(":1: from another matrix"), std::string::npos);
  EXPECT_EQ(merge_error({file_of("empty", "")}), "no lines in the files given");
  EXPECT_NE(
      merge_error({file_of("junk", "{\"case\": 1}\n")}).find("not a caligo qtg line (no 'cases')"),
      std::string::npos);
  EXPECT_EQ(merge_error({"/nonexistent/shard.jsonl"}), "cannot read /nonexistent/shard.jsonl");
}

TEST(QtgShards, ACaseThatCannotBeSetUpNamesTheMatrixAndTheCase) {
  const QtgMatrix m = small_matrix();
  setup::ConditionSettings base;
  base.threshold.model = "custom";  // without a calibration: every case refuses it
  std::ostringstream lines;
  try {
    (void)run_qtg_shard(m, Shard{1, 1}, base, "", lines);
    FAIL() << "ran";
  } catch (const setup::SettingError& e) {
    EXPECT_EQ(e.option(), "--matrix");
    const std::string w = e.what();
    EXPECT_EQ(w.rfind("--matrix: case 0 (", 0), 0u) << w;
    EXPECT_NE(w.find("\"rvr\":\"600ft\""), std::string::npos) << w;
    EXPECT_NE(w.find("--calibration: the custom threshold model needs a calibration file"),
              std::string::npos)
        << w;
  }
  EXPECT_EQ(lines.str(), "");
}

// The tables printed without --json hold the result's values: a features item's verdict per mode,
// a demo case's RVR seen in feet in each mode and its largest energy error.
TEST(TextTables, TheFeaturesAndDemoTablesShowTheResultsValues) {
  FeatureResult f;
  f.item.item = "2a";
  f.item.distance_m = 1852.0;
  f.item.description = "approach lights";
  f.applicable = true;
  f.pass = false;
  f.modes[0].seen = true;
  f.modes[1].seen = false;
  f.modes[2].seen = true;
  QtgCaseResult r;
  r.result = {
      {"visibility_m", 1609.0}, {"visibility_as", "mor"}, {"conditions", {{"rvr_m", 1200.0}}}};
  const std::string features = features_table_text({&f, 1}, r);
  EXPECT_NE(features.find("2a        1852 m  seen           NOT SEEN       seen           FAIL  "
                          "approach lights"),
            std::string::npos)
      << features;
  EXPECT_NE(features.find("visibility 1609 m (MOR), RVR read 1200 m: FAIL"), std::string::npos);

  const auto mode = [](double seen_m, int raster, int beam) {
    return Result{{"rvr_seen_m", seen_m}, {"raster_lights", raster}, {"calligraphic_lights", beam}};
  };
  DemoRun run;
  run.scene = "s";
  run.display = "d";
  run.summary = {{"cases",
                  {{{"case", "CAT I night"},
                    {"rvr_set_ft", 1800.0},
                    {"modes",
                     {{"raster", mode(548.64, 1, 0)},
                      {"calligraphic", mode(0.3048 * 1700, 0, 1)},
                      {"mixed", mode(0.3048 * 1790, 40, 20)},
                      {"split", mode(0.3048 * 1810, 30, 30)}}},
                    {"max_energy_error", 0.001},
                    {"mixed_max_energy_error", 0.0123},
                    {"split_max_energy_error", 0.002},
                    {"pass", true}}}},
                 {"out", "demo-out"}};
  const std::string demo = demo_table_text(run, 12.34);
  EXPECT_NE(demo.find("CAT I night        1800 ft   1800 / 1700 / 1790 / 1810 ft"),
            std::string::npos)
      << demo;
  EXPECT_NE(demo.find("40 / 20; 30 / 30"), std::string::npos);
  EXPECT_NE(demo.find("1.23 %"), std::string::npos);
  EXPECT_NE(demo.find("files: demo-out/"), std::string::npos);
  EXPECT_NE(demo.find("; 12.3 s"), std::string::npos);
}

}  // namespace
}  // namespace caligo::emulator
