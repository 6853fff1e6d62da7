// `check_run` (analysis/include/certnav/analysis/run_check.hpp) in-process, the rooms together: a genuine
// hybrid run of Scene 1 passes with every claim recomputed; the field alone on Scene 1 deadlocks, and
// its check finds every claim holding yet does not pass (a sound run that did not succeed is no
// evidence of success); and a run directory without its trace leaves the trace's claims "not checked",
// which fails all_hold() even where every other claim holds.
#include "certnav/analysis/run_check.hpp"

#include "certnav/analysis/run_record.hpp"
#include "test_utilities/genuine_runs.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

namespace certnav {
namespace {

namespace fs = std::filesystem;
using test::verdict_of;
using test::verdicts_text;

class CheckRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<test::TempDir>();
    test::make_run(hybrid_dir(), Method::kHybrid);
    test::make_run(field_dir(), Method::kField);
  }
  static void TearDownTestSuite() { dir_.reset(); }
  static fs::path hybrid_dir() { return *dir_ / "hybrid"; }
  static fs::path field_dir() { return *dir_ / "field"; }

  static std::unique_ptr<test::TempDir> dir_;
};
std::unique_ptr<test::TempDir> CheckRun::dir_;

bool has_verdict(const RunCheckReport& report, const std::string& claim) {
  return std::any_of(report.verdicts.begin(), report.verdicts.end(),
                     [&](const ClaimVerdict& v) { return v.claim == claim; });
}

TEST_F(CheckRun, AGenuineHybridRunPassesWithEveryClaimRecomputed) {
  const RunCheckReport report = check_run(hybrid_dir());
  EXPECT_TRUE(report.passed()) << verdicts_text(report.verdicts);
  EXPECT_TRUE(report.all_hold());
  EXPECT_EQ(report.status, RunStatus::kSuccess);
  // Every room had its say: the inputs, the escapes, the replay, the status.
  for (const char* claim : {"manifest.outputs", "inputs.scene", "inputs.resolved_scene", "trace.rows",
                            "certificates.tied", "escapes.executed", "closed_loop.solution", "workspace", "status"}) {
    EXPECT_TRUE(verdict_of(report.verdicts, claim).holds) << claim << "\n" << verdicts_text(report.verdicts);
  }
  ASSERT_NE(report.prepared, nullptr);
  ASSERT_NE(report.trace, nullptr);
  EXPECT_EQ(report.trace->t.size(), read_run_summary(hybrid_dir()).trace.rows);
  EXPECT_FALSE(report.lyapunov.empty());
}

TEST_F(CheckRun, ADeadlockedFieldRunHoldsEveryClaimButDoesNotPass) {
  const RunCheckReport report = check_run(field_dir());
  EXPECT_EQ(report.status, RunStatus::kDeadlock);
  EXPECT_TRUE(report.all_hold()) << verdicts_text(report.verdicts);
  EXPECT_TRUE(verdict_of(report.verdicts, "status").holds);  // the deadlock is borne out by its event and the last row
  EXPECT_FALSE(report.passed());
}

TEST_F(CheckRun, ARunWithoutItsTraceLeavesTheTraceClaimsNotCheckedWhichFails) {
  test::TempDir scratch;
  const fs::path copy = test::copy_run(hybrid_dir(), scratch / "run");
  fs::remove(copy / run_files::kTrace);
  // (and gone from the manifest as well, so that nothing else fails: what is left is only unchecked)
  nlohmann::json manifest = test::read_json(copy / run_files::kManifest);
  manifest["outputs"].erase(run_files::kTrace);
  test::write_json(copy / run_files::kManifest, manifest);

  const RunCheckReport report = check_run(copy);
  const ClaimVerdict trace = verdict_of(report.verdicts, "trace");
  EXPECT_FALSE(trace.checked) << verdicts_text(report.verdicts);
  EXPECT_FALSE(trace.holds);
  for (const ClaimVerdict& v : report.verdicts) {
    if (v.claim != "trace") {
      EXPECT_TRUE(v.holds && v.checked) << verdicts_text(report.verdicts);
    }
  }
  // Nothing that needs the trace is claimed to hold: it is simply absent.
  for (const char* claim :
       {"trace.rows", "certificates.tied", "escapes.executed", "closed_loop.solution", "workspace", "status"}) {
    EXPECT_FALSE(has_verdict(report, claim)) << claim;
  }
  EXPECT_FALSE(report.status.has_value());
  EXPECT_EQ(report.trace, nullptr);
  EXPECT_FALSE(report.all_hold());
  EXPECT_FALSE(report.passed());
}

}  // namespace
}  // namespace certnav
