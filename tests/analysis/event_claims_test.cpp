// events.jsonl held to its places: a genuine run's events all stand where their types belong, and a bogus
// deadlock, arrival, escape end, budget event or an event between rows, each added alone (the manifest
// rehashed), fails events.placed; an arrival left out or declared late fails events.arrivals; the summary's
// arrival times, makespan and flowtime, each edited alone, fail the verdict of their own name.
#include "certnav/analysis/run_check.hpp"
#include "certnav/analysis/run_trace.hpp"
#include "test_utilities/genuine_runs.hpp"
#include "test_utilities/temp_dir.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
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
    std::vector<ClaimVerdict> verdicts = check_run(dir, test::without_proof()).verdicts;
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
    std::vector<ClaimVerdict> verdicts = check_run(dir, test::without_proof()).verdicts;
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

// The summary's arrival times (summary.arrival_t_s), makespan (summary.makespan_s) and flowtime
// (summary.flowtime_s) against the arrival events and the last row: a genuine success and a genuine timeout
// pass, and each of them edited alone in summary.json (the manifest rehashed) fails its own verdict.
class ArrivalTimeClaims : public EventClaims {
 protected:
  static void SetUpTestSuite() {
    EventClaims::SetUpTestSuite();
    // A run stopped at 6 s of simulated time: a timeout, with robots that have not arrived.
    RunRequest request;
    request.scene = test::kScene1;
    request.method = Method::kHybrid;
    request.planner = PlannerChoice::kEst;
    request.robots = 4;
    request.timeout_s = 6.0;
    request.out = timed_out().string();
    simulate_run(request);
  }
  static fs::path timed_out() { return dir_->path() / "timeout"; }
  // A copy of `run` with its summary.json edited by `edit`, rehashed; its check's verdicts.
  static std::vector<ClaimVerdict> with_summary(const fs::path& run, const std::function<void(nlohmann::json&)>& edit) {
    const fs::path dir = test::copy_run(run, dir_->path() / "forged");
    nlohmann::json s = test::read_json(dir / run_files::kSummary);
    edit(s);
    test::write_json(dir / run_files::kSummary, s);
    test::rehash_outputs(dir);
    std::vector<ClaimVerdict> verdicts = check_run(dir, test::without_proof()).verdicts;
    fs::remove_all(dir);
    return verdicts;
  }
  static bool holds(const std::vector<ClaimVerdict>& verdicts, const std::string& claim) {
    const ClaimVerdict v = test::verdict_of(verdicts, claim);
    return v.holds && v.checked;
  }
};

TEST_F(ArrivalTimeClaims, AGenuineSuccessAndAGenuineTimeoutPass) {
  const RunCheckReport success = check_run(genuine());
  EXPECT_TRUE(success.passed()) << test::verdicts_text(success.verdicts);
  for (const char* claim : {"summary.arrival_t_s", "summary.makespan_s", "summary.flowtime_s"})
    EXPECT_TRUE(holds(success.verdicts, claim)) << claim;
  const RunSummary s = read_run_summary(genuine());
  ASSERT_EQ(s.status, RunStatus::kSuccess);
  EXPECT_EQ(s.makespan_s, s.sim_time_s);
  ASSERT_TRUE(s.flowtime_s.has_value());
  EXPECT_GT(*s.flowtime_s, 0.0);

  const RunSummary t = read_run_summary(timed_out());
  ASSERT_EQ(t.status, RunStatus::kTimeout);
  EXPECT_FALSE(t.makespan_s || t.flowtime_s);
  ASSERT_TRUE(std::any_of(t.robots.begin(), t.robots.end(), [](const RobotOutcome& r) { return !r.arrival_t_s; }));
  const RunCheckReport timeout = check_run(timed_out());
  for (const char* claim : {"summary.arrival_t_s", "summary.makespan_s", "summary.flowtime_s"})
    EXPECT_TRUE(holds(timeout.verdicts, claim)) << claim << "\n" << test::verdicts_text(timeout.verdicts);
}

TEST_F(ArrivalTimeClaims, AnArrivalTimeThatIsNotItsEventsFails) {
  // Moved to the run's start, to null, and for a robot that never arrived, invented.
  EXPECT_TRUE(test::fails(with_summary(genuine(), [](nlohmann::json& s) { s["robots"][0]["arrival_t_s"] = 0.0; }),
                          "summary.arrival_t_s"));
  EXPECT_TRUE(test::fails(with_summary(genuine(), [](nlohmann::json& s) { s["robots"][2]["arrival_t_s"] = nullptr; }),
                          "summary.arrival_t_s"));
  const RunSummary t = read_run_summary(timed_out());
  const auto late = static_cast<std::size_t>(
      std::find_if(t.robots.begin(), t.robots.end(), [](const RobotOutcome& r) { return !r.arrival_t_s; }) -
      t.robots.begin());
  ASSERT_LT(late, t.robots.size());
  EXPECT_TRUE(test::fails(with_summary(timed_out(), [&](nlohmann::json& s) { s["robots"][late]["arrival_t_s"] = 5.0; }),
                          "summary.arrival_t_s"));
}

TEST_F(ArrivalTimeClaims, AMakespanThatIsNotTheSuccessTimeFails) {
  // The largest first arrival instead of the success (earlier when a robot was pushed out; never later).
  const RunSummary s = read_run_summary(genuine());
  double last_arrival = 0.0;
  for (const RobotOutcome& r : s.robots) last_arrival = std::max(last_arrival, r.arrival_t_s.value_or(0.0));
  const double forged = last_arrival < s.sim_time_s ? last_arrival : s.sim_time_s - 1.0;
  EXPECT_TRUE(
      test::fails(with_summary(genuine(), [&](nlohmann::json& j) { j["makespan_s"] = forged; }), "summary.makespan_s"));
  EXPECT_TRUE(
      test::fails(with_summary(genuine(), [](nlohmann::json& j) { j["makespan_s"] = nullptr; }), "summary.makespan_s"));
  // A run that did not succeed has none, not its end time.
  EXPECT_TRUE(test::fails(with_summary(timed_out(), [](nlohmann::json& j) { j["makespan_s"] = j["sim_time_s"]; }),
                          "summary.makespan_s"));
}

TEST_F(ArrivalTimeClaims, AFlowtimeThatIsNotTheSumOfTheArrivalsFails) {
  EXPECT_TRUE(test::fails(
      with_summary(genuine(), [](nlohmann::json& j) { j["flowtime_s"] = j["flowtime_s"].get<double>() - 1.0; }),
      "summary.flowtime_s"));
  EXPECT_TRUE(
      test::fails(with_summary(genuine(), [](nlohmann::json& j) { j["flowtime_s"] = nullptr; }), "summary.flowtime_s"));
  // The sum of the arrivals a timeout does have is no flowtime either.
  EXPECT_TRUE(test::fails(with_summary(timed_out(),
                                       [](nlohmann::json& j) {
                                         double sum = 0.0;
                                         for (const auto& r : j["robots"])
                                           if (r["arrival_t_s"].is_number()) sum += r["arrival_t_s"].get<double>();
                                         j["flowtime_s"] = sum;
                                       }),
                          "summary.flowtime_s"));
  // A forger who edits an arrival time and the flowtime to match is caught at the arrival time.
  const auto both = with_summary(genuine(), [](nlohmann::json& j) {
    const double t0 = j["robots"][0]["arrival_t_s"].get<double>();
    j["robots"][0]["arrival_t_s"] = t0 - 0.5;
    j["flowtime_s"] = j["flowtime_s"].get<double>() - 0.5;
  });
  EXPECT_TRUE(test::fails(both, "summary.arrival_t_s"));
  EXPECT_TRUE(test::fails(both, "summary.flowtime_s"));
}

}  // namespace
}  // namespace certnav
