// events.jsonl held to its places: a genuine run's events all stand where their types belong, and a bogus
// deadlock, arrival, escape end, budget event or an event between rows, each added alone (the manifest
// rehashed), fails events.placed; an arrival left out or declared late fails events.arrivals.
#include "certnav/analysis/run_check.hpp"
#include "certnav/analysis/run_trace.hpp"
#include "test_utilities/genuine_runs.hpp"
#include "test_utilities/temp_dir.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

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

// The arrival rule replayed (events.arrivals): a robot that reaches its goal in the field must have its arrival
// declared, at the first field row within its goal tolerance or earlier on the tolerance circle, not later.
class ArrivalClaims : public EventClaims {
 protected:
  // The genuine run with events.jsonl rewritten by `edit` (its lines in, its lines out), rehashed; its verdicts.
  static std::vector<ClaimVerdict> with_events(
      const std::function<std::vector<std::string>(std::vector<std::string>)>& edit) {
    std::vector<std::string> lines;
    {
      std::ifstream in(genuine() / "events.jsonl");
      for (std::string line; std::getline(in, line);) lines.push_back(line);
    }
    const fs::path dir = test::copy_run(genuine(), dir_->path() / "forged");
    {
      std::ofstream out(dir / "events.jsonl", std::ios::trunc);
      for (const std::string& line : edit(lines)) out << line << "\n";
    }
    test::rehash_outputs(dir);
    std::vector<ClaimVerdict> verdicts = check_run(dir).verdicts;
    fs::remove_all(dir);
    return verdicts;
  }
  static std::size_t first_arrival(const std::vector<std::string>& lines) {
    for (std::size_t k = 0; k < lines.size(); ++k)
      if (lines[k].find(R"("type":"arrival")") != std::string::npos) return k;
    return lines.size();
  }
};

TEST_F(ArrivalClaims, AGenuineRunsArrivalsFollowTheRule) {
  EXPECT_TRUE(test::verdict_of(check_run(genuine()).verdicts, "events.arrivals").holds);
}

TEST_F(ArrivalClaims, AnArrivalLeftOutFails) {
  EXPECT_TRUE(test::fails(with_events([](std::vector<std::string> lines) {
                            lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(first_arrival(lines)));
                            return lines;
                          }),
                          "events.arrivals"));
}

TEST_F(ArrivalClaims, AnArrivalDeclaredLaterThanTheRuleFails) {
  // The same robot's arrival moved to the run's last row, where every robot is home (a field row within the
  // tolerance, so events.placed alone would take it).
  const RunTrace trace = read_trace(run_files::trace_in(genuine()), 4);
  const double last = trace.t.back();
  const auto verdicts = with_events([&](std::vector<std::string> lines) {
    const std::size_t k = first_arrival(lines);
    nlohmann::json e = nlohmann::json::parse(lines[k]);
    e["t"] = last;
    lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(k));
    lines.push_back(e.dump());
    return lines;
  });
  EXPECT_TRUE(test::fails(verdicts, "events.arrivals"));
  EXPECT_TRUE(test::verdict_of(verdicts, "events.placed").holds);
}

}  // namespace
}  // namespace certnav
