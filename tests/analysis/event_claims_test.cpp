// events.jsonl held to its places: a genuine run's events all stand where their types belong, and a bogus
// deadlock, arrival, escape end, budget event or an event between rows, each added alone (the manifest
// rehashed), fails events.placed.
#include "certnav/analysis/run_check.hpp"
#include "certnav/analysis/run_trace.hpp"
#include "test_utilities/genuine_runs.hpp"
#include "test_utilities/temp_dir.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>

namespace certnav {
namespace {

namespace fs = std::filesystem;

class EventClaims : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir;
    test::make_run(genuine(), Method::kHybrid, PlannerChoice::kEst);
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path genuine() { return dir_->path() / "run"; }
  // A copy of the genuine run with `line` appended to events.jsonl, rehashed; its check's verdicts.
  static std::vector<ClaimVerdict> with_event(const std::string& line) {
    const fs::path dir = test::copy_run(genuine(), dir_->path() / "forged");
    std::ofstream(dir / "events.jsonl", std::ios::app) << line << "\n";
    test::rehash_outputs(dir);
    std::vector<ClaimVerdict> verdicts = check_run(dir).verdicts;
    fs::remove_all(dir);
    return verdicts;
  }
  // The time of a field row in the middle of the run, at which nothing happened.
  static double quiet_field_row() {
    const RunTrace trace = read_trace(run_files::trace_in(genuine()), 4);
    for (std::size_t k = trace.t.size() / 3; k < trace.t.size(); ++k) {
      if (trace.phase[k] == trace_columns::kField && trace.phase[k + 1] == trace_columns::kField) return trace.t[k];
    }
    return 0.0;
  }
  static test::TempDir* dir_;
};
test::TempDir* EventClaims::dir_ = nullptr;

std::string event(const char* type, double t, const std::string& robots) {
  return fmt::format(R"({{"detail":"","robots":{},"size":0.0,"t":{:.17g},"type":"{}"}})", robots, t, type);
}

TEST_F(EventClaims, EveryEventOfAGenuineRunIsWhereItsTypeBelongs) {
  const RunCheckReport report = check_run(genuine());
  EXPECT_TRUE(report.passed()) << test::verdicts_text(report.verdicts);
  EXPECT_TRUE(test::verdict_of(report.verdicts, "events.placed").holds);
}

TEST_F(EventClaims, ABogusEventFailsWhereverItIsPut) {
  const double t = quiet_field_row();
  ASSERT_GT(t, 0.0);
  EXPECT_TRUE(test::fails(with_event(event("deadlock", t, "[0]")), "events.placed"));          // answered by no call
  EXPECT_TRUE(test::fails(with_event(event("arrival", t, "[0]")), "events.placed"));           // far from its goal
  EXPECT_TRUE(test::fails(with_event(event("escape_end", t, "[]")), "events.placed"));         // in the field
  EXPECT_TRUE(test::fails(with_event(event("escape_cap", t, "[0]")), "events.placed"));        // before the end
  EXPECT_TRUE(test::fails(with_event(event("deadlock", t + 1e-9, "[0]")), "events.placed"));   // between rows
  EXPECT_TRUE(test::fails(with_event(event("escape_certified", t, "[7]")), "events.placed"));  // no such robot
}

}  // namespace
}  // namespace certnav
