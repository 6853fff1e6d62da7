// certnav bench's records and tables with makespan and flowtime: a record carries summary.json's two (null when
// the run has none) and reads back the same; a record written before bench kept them (the committed ones of
// results/) still reads, as unknown; a configuration's median and largest are over its solved runs, and unknown
// ("–" in the markdown, empty in the CSV) when a solved run's record has no figure; the OMPL log carries both.
#include "certnav/analysis/bench_stats.hpp"

#include "certnav/lib/input_error.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace certnav {
namespace {

namespace fs = std::filesystem;

BenchRecord record(std::uint64_t seed, bool solved, double makespan_s, double flowtime_s) {
  BenchRecord r;
  r.spec = {"scene1", 4, "hybrid", seed};
  r.status = solved ? "success" : "deadlock";
  r.check_holds = true;
  r.solved = solved;
  r.planning_time_s = 0.1 * static_cast<double>(seed);
  r.wall_time_s = 1.0;
  r.sim_time_s = solved ? makespan_s : 300.0;
  r.min_clearance_obstacle_m = 0.01;
  r.min_clearance_robot_m = 0.02;
  r.min_funnel_margin_m = std::nan("");
  r.makespan_s = makespan_s;
  r.flowtime_s = flowtime_s;
  return r;
}

TEST(BenchStats, ARecordKeepsItsMakespanAndFlowtime) {
  const BenchRecord solved = record(1, true, 41.5, 120.25);
  const nlohmann::json j = record_to_json(solved);
  EXPECT_EQ(j.at("makespan_s"), 41.5);
  EXPECT_EQ(j.at("flowtime_s"), 120.25);
  const BenchRecord back = record_from_json(j, "runs.jsonl:1");
  EXPECT_EQ(back.makespan_s, 41.5);
  EXPECT_EQ(back.flowtime_s, 120.25);
  EXPECT_EQ(record_to_json(back), j);
  // A run that did not succeed has none: null in the record, NaN read back.
  const nlohmann::json failed = record_to_json(record(2, false, std::nan(""), std::nan("")));
  EXPECT_TRUE(failed.at("makespan_s").is_null());
  EXPECT_TRUE(failed.at("flowtime_s").is_null());
  EXPECT_TRUE(std::isnan(record_from_json(failed, "runs.jsonl:2").makespan_s));
  // A value of another type is refused, naming the field.
  nlohmann::json wrong = j;
  wrong["makespan_s"] = "41.5";
  EXPECT_THROW((void)record_from_json(wrong, "runs.jsonl:3"), InputError);
}

TEST(BenchStats, ARecordWrittenBeforeTheFieldsReadsAsUnknown) {
  nlohmann::json old = record_to_json(record(1, true, 41.5, 120.25));
  old.erase("makespan_s");
  old.erase("flowtime_s");
  const BenchRecord r = record_from_json(old, "runs.jsonl:1");
  EXPECT_TRUE(std::isnan(r.makespan_s));
  EXPECT_TRUE(std::isnan(r.flowtime_s));
  EXPECT_TRUE(r.solved);
  // Every committed record of results/escape-portfolio/ predates them: each file reads, and its table says "–".
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(CERTNAV_RESULTS_DIR) / "escape-portfolio")) {
    if (entry.path().extension() != ".jsonl") continue;
    ++files;
    const std::vector<BenchRecord> records = read_bench_records(entry.path());
    ASSERT_FALSE(records.empty()) << entry.path();
    for (const BenchRow& row : summarize(records)) {
      EXPECT_TRUE(std::isnan(row.median_makespan_s) && std::isnan(row.max_flowtime_s)) << entry.path();
    }
  }
  EXPECT_GE(files, 1U);
}

TEST(BenchStats, TheTablesHaveTheMedianAndLargestOverTheSolvedRuns) {
  // Three solved runs and one deadlock (whose figures, had it any, would not count).
  const std::vector<BenchRecord> records{record(1, true, 40.0, 100.0), record(2, true, 60.0, 130.0),
                                         record(3, true, 50.0, 160.0), record(4, false, 900.0, 2000.0)};
  const std::vector<BenchRow> rows = summarize(records);
  ASSERT_EQ(rows.size(), 1U);
  EXPECT_EQ(rows[0].median_makespan_s, 50.0);
  EXPECT_EQ(rows[0].max_makespan_s, 60.0);
  EXPECT_EQ(rows[0].median_flowtime_s, 130.0);
  EXPECT_EQ(rows[0].max_flowtime_s, 160.0);
  const std::string markdown = rows_to_markdown(rows);
  EXPECT_NE(markdown.find("| median makespan [s] | max makespan [s] | median flowtime [s] | max flowtime [s] |"),
            std::string::npos)
      << markdown;
  EXPECT_NE(markdown.find("| 50.00 | 60.00 | 130.00 | 160.00 |"), std::string::npos) << markdown;
  const std::string csv = rows_to_csv(rows);
  EXPECT_NE(csv.find("median_makespan_s,max_makespan_s,median_flowtime_s,max_flowtime_s"), std::string::npos);
  EXPECT_NE(csv.find(",50,60,130,160,"), std::string::npos) << csv;
}

TEST(BenchStats, ASolvedRunWithoutTheFiguresMakesTheConfigurationsUnknown) {
  // (a merge of an old sweep's records with a new one's: the median of some solved runs is not the configuration's)
  const std::vector<BenchRecord> records{record(1, true, 40.0, 100.0), record(2, true, std::nan(""), std::nan(""))};
  const std::vector<BenchRow> rows = summarize(records);
  ASSERT_EQ(rows.size(), 1U);
  EXPECT_TRUE(std::isnan(rows[0].median_makespan_s) && std::isnan(rows[0].max_makespan_s));
  EXPECT_TRUE(std::isnan(rows[0].median_flowtime_s) && std::isnan(rows[0].max_flowtime_s));
  EXPECT_FALSE(std::isnan(rows[0].median_planning_s));
  EXPECT_NE(rows_to_markdown(rows).find("| – | – | – | – |"), std::string::npos) << rows_to_markdown(rows);
  EXPECT_NE(rows_to_csv(rows).find(",,,,"), std::string::npos) << rows_to_csv(rows);
  // No solved run at all: unknown too.
  const std::vector<BenchRow> none = summarize({record(3, false, std::nan(""), std::nan(""))});
  EXPECT_TRUE(std::isnan(none[0].median_makespan_s));
}

TEST(BenchStats, TheOmplLogCarriesMakespanAndFlowtimePerRun) {
  OmplLogHeader header;
  header.experiment = "scene1-4";
  const std::string log =
      ompl_benchmark_log(header, {record(1, true, 40.0, 100.0), record(2, false, std::nan(""), std::nan(""))});
  EXPECT_NE(log.find("14 properties for each run\n"), std::string::npos) << log;
  EXPECT_NE(log.find("verification_time REAL\nmakespan REAL\nflowtime REAL\n2 runs\n"), std::string::npos) << log;
  // Each run's line: 14 values, the last two its makespan and flowtime (empty when it has none).
  EXPECT_NE(log.find("; 40; 100; \n"), std::string::npos) << log;
  EXPECT_NE(log.find("; ; ; \n"), std::string::npos) << log;
}

}  // namespace
}  // namespace certnav
