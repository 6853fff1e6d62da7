// The committed study sample (results/paper-study/sample/, bench/study-sample.sh) re-checks in a clone
// that did not write it: its runs with their traces pass `certnav check` whole, a run whose trace was
// left out passes `check --rerun` (the trace regenerated against the manifest's SHA-256), and its records
// are the seed-1 records of the committed study. bench/recheck-study-sample.sh re-runs all 30.
#include "test_utilities/run_certnav.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <map>

namespace certnav {
namespace {

namespace fs = std::filesystem;
using test::run_certnav;

const fs::path kSample = fs::path(CERTNAV_RESULTS_DIR) / "paper-study" / "sample";

std::map<std::string, nlohmann::json> records(const fs::path& file) {
  std::map<std::string, nlohmann::json> out;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    nlohmann::json r = nlohmann::json::parse(line);
    out[r["id"].get<std::string>()] = r;
  }
  return out;
}

bool succeeded(const fs::path& run) {
  std::ifstream in(run / "summary.json");
  return nlohmann::json::parse(in)["status"] == "success";
}

TEST(StudySample, RecordsAreTheStudysSeedOneRecords) {
  const auto sample = records(kSample / "runs.jsonl");
  const auto study = records(kSample.parent_path() / "runs.jsonl");
  ASSERT_EQ(sample.size(), 30U);
  for (const auto& [id, r] : sample) {
    ASSERT_TRUE(study.contains(id)) << id;
    EXPECT_TRUE(fs::is_directory(kSample / id)) << id;
    for (const char* field :
         {"status", "escapes", "min_clearance_obstacle_m", "min_clearance_robot_m", "min_funnel_margin_m", "sim_time_s",
          "makespan_s", "flowtime_s", "violations", "solved", "check_holds"}) {
      EXPECT_EQ(r[field], study.at(id)[field]) << id << " " << field;
    }
  }
}

TEST(StudySample, EveryRunThatKeptItsTraceChecksWhole) {
  std::size_t checked = 0;
  for (const auto& entry : fs::directory_iterator(kSample)) {
    if (!fs::exists(entry.path() / "trace.csv.gz")) continue;
    const auto r = run_certnav({"check", entry.path().string(), "--scenes", CERTNAV_SCENES_DIR});
    EXPECT_EQ(r.exit_code, succeeded(entry.path()) ? 0 : 1) << r.output;
    EXPECT_EQ(r.output.find("FAILS  "), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("NOT CHECKED"), std::string::npos) << r.output;
    ++checked;
  }
  EXPECT_GE(checked, 1U);
}

TEST(StudySample, ARunWithoutItsTraceChecksWithRerun) {
  const fs::path run = kSample / "scene1-4-hybrid-est-s1";
  ASSERT_FALSE(fs::exists(run / "trace.csv.gz")) << "the sample should leave this trace out; pick another run";
  const auto plain = run_certnav({"check", run.string(), "--scenes", CERTNAV_SCENES_DIR});
  EXPECT_EQ(plain.exit_code, 1) << plain.output;
  EXPECT_NE(plain.output.find("NOT CHECKED"), std::string::npos) << plain.output;
  const auto rerun = run_certnav({"-q", "check", run.string(), "--scenes", CERTNAV_SCENES_DIR, "--rerun"});
  EXPECT_EQ(rerun.exit_code, 0) << rerun.output;
  EXPECT_NE(rerun.output.find("regenerated with the manifest's SHA-256"), std::string::npos) << rerun.output;
}

}  // namespace
}  // namespace certnav
