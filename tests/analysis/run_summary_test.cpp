// summary.json as the typed run record: every committed summary reads and writes back unchanged, the reader
// refuses what the record does not know, and every key has a role — each claim one that `certnav check`
// recomputes: a genuine run's summary edited at that key fails the verdict that the key names.
#include "certnav/analysis/run_summary.hpp"
#include "certnav/analysis/run_check.hpp"
#include "certnav/lib/file_digest.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"
#include "certnav/sim/simulate_run.hpp"
#include "test_utilities/genuine_runs.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <map>
#include <set>

namespace certnav {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> sample_summaries() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(fs::path(CERTNAV_RESULTS_DIR) / "paper-study" / "sample")) {
    if (fs::exists(entry.path() / "summary.json")) files.push_back(entry.path() / "summary.json");
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Every key of `j` at every depth as summary_keys() spells it: "a", "a.b", "a[].b".
void collect_paths(const nlohmann::json& j, const std::string& prefix, std::set<std::string>& out) {
  if (!j.is_object()) return;
  for (const auto& [key, value] : j.items()) {
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    out.insert(path);
    if (key == "parameters" || key == "versions") continue;  // (typed by lib's parameters and as a name → version map)
    if (value.is_object()) collect_paths(value, path, out);
    if (value.is_array()) {
      for (const nlohmann::json& element : value) collect_paths(element, path + "[]", out);
    }
  }
}

const SummaryKey* key_of(const std::string& path) {
  for (const SummaryKey& k : summary_keys()) {
    if (path == k.path) return &k;
  }
  return nullptr;
}

TEST(RunSummary, EveryCommittedSummaryReadsAndWritesBackUnchanged) {
  const std::vector<fs::path> files = sample_summaries();
  ASSERT_GE(files.size(), 30U);
  for (const fs::path& file : files) {
    const nlohmann::json written = parse_json_file(file.string());
    EXPECT_EQ(to_json(run_summary_from_json(written, file.string())), written) << file;
  }
}

TEST(RunSummary, EveryKeyOfEveryCommittedSummaryHasARole) {
  for (const fs::path& file : sample_summaries()) {
    std::set<std::string> paths;
    collect_paths(parse_json_file(file.string()), "", paths);
    for (const std::string& path : paths)
      EXPECT_NE(key_of(path), nullptr) << path << " of " << file << " has no role in summary_keys()";
  }
  for (const SummaryKey& k : summary_keys()) {
    EXPECT_EQ(k.role == SummaryKeyRole::kClaim, std::string(k.checked_by).size() > 0)
        << k.path << ": a claim names its verdict, nothing else does";
  }
}

TEST(RunSummary, TheReaderRefusesAnUnknownAMissingOrAMistypedField) {
  const fs::path file = sample_summaries().front();
  const nlohmann::json genuine = parse_json_file(file.string());
  const auto message = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json j = genuine;
    edit(j);
    try {
      (void)run_summary_from_json(j, "summary.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(
      message([](nlohmann::json& j) { j["min_clearance_between_robots"] = 1.0; }).find("min_clearance_between_robots"),
      std::string::npos);
  EXPECT_NE(message([](nlohmann::json& j) { j["integrator"]["steps_taken"] = 1; }).find("integrator.steps_taken"),
            std::string::npos);
  EXPECT_NE(message([](nlohmann::json& j) { j.erase("sim_time_s"); }).find("sim_time_s"), std::string::npos);
  EXPECT_NE(message([](nlohmann::json& j) { j["status"] = "arrived"; }).find("status"), std::string::npos);
  EXPECT_NE(message([](nlohmann::json& j) { j["seed"] = -3; }).find("seed"), std::string::npos);
  EXPECT_NE(message([](nlohmann::json& j) { j["robots"][0]["arrived"] = 1; }).find("robots[0].arrived"),
            std::string::npos);
  EXPECT_NE(message([](nlohmann::json& j) { j["format"] = "certnav-run/2"; }).find("format"), std::string::npos);
  EXPECT_EQ(message([](nlohmann::json&) {}), "accepted");
}

TEST(RunSummary, WithoutCostsDropsExactlyTheCostKeys) {
  const nlohmann::json genuine = parse_json_file(sample_summaries().front().string());
  const nlohmann::json lean = summary_without_costs(genuine);
  std::set<std::string> before, after;
  collect_paths(genuine, "", before);
  collect_paths(lean, "", after);
  for (const std::string& path : before) {
    EXPECT_EQ(after.contains(path), key_of(path)->role != SummaryKeyRole::kCost) << path;
  }
  EXPECT_FALSE(lean["integrator"].contains("rhs_calls"));
  EXPECT_TRUE(lean["integrator"].contains("steps"));
}

// The must-fail half: a genuine run with escapes, its summary edited at one claim key at a time (the
// manifest rehashed, as a forger would), is refused by check — by the very verdict the key names.
class SummaryClaims : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    runs_ = new test::TempDir;
    RunRequest request;
    request.scene = std::string(CERTNAV_SCENES_DIR) + "/scene1.json";
    request.method = Method::kHybrid;
    request.planner = PlannerChoice::kEst;
    request.robots = 4;
    request.out = (runs_->path() / "run").string();
    ASSERT_EQ(simulate_run(request).exit_code(), 0);
  }
  static void TearDownTestSuite() { delete runs_; }
  static test::TempDir* runs_;
};
test::TempDir* SummaryClaims::runs_ = nullptr;

void rehash(const fs::path& dir) {
  nlohmann::json m = parse_json_file((dir / "manifest.json").string());
  for (auto& [name, digest] : m["outputs"].items()) digest = *file_sha256(dir / name);
  std::ofstream(dir / "manifest.json") << m.dump(2) << "\n";
}

// A different value of the same type, one the reader accepts: what a forger would write at `path`.
void forge(nlohmann::json& j, const std::string& path) {
  static const std::map<std::string, std::function<void(nlohmann::json&)>> kByPath{
      {"status", [](nlohmann::json& s) { s["status"] = "timeout"; }},
      {"method", [](nlohmann::json& s) { s["method"] = "centralized"; }},
      {"planner", [](nlohmann::json& s) { s["planner"] = "rrt-connect"; }},
      {"scene", [](nlohmann::json& s) { s["scene"] = "scene2"; }},
      {"robots", [](nlohmann::json& s) { s["robots"].erase(s["robots"].size() - 1); }},
      {"certificates", [](nlohmann::json& s) { s["certificates"].push_back("certificates/escape-000.json"); }},
      {"planner_calls", [](nlohmann::json& s) { s["planner_calls"].erase(0); }},
      {"planner_calls[].certificate",
       [](nlohmann::json& s) { s["planner_calls"][0]["certificate"] = "certificates/escape-001.json"; }},
      {"planner_calls[].robots",
       [](nlohmann::json& s) {
         s["planner_calls"][0]["robots"] = {0, 1, 2, 3};
       }},
      {"planner_calls[].t",
       [](nlohmann::json& s) { s["planner_calls"][0]["t"] = s["planner_calls"][0]["t"].get<double>() + 0.5; }},
      {"planner_calls[].executed",
       [](nlohmann::json& s) { s["planner_calls"][0]["executed"] = !s["planner_calls"][0]["executed"].get<bool>(); }},
      {"trace", [](nlohmann::json& s) { s["trace"]["rows"] = s["trace"]["rows"].get<long>() + 1; }},
      {"disc_cover", [](nlohmann::json& s) { s["disc_cover"]["epsilon_m"] = 0.07; }},
      {"disc_cover.coverage", [](nlohmann::json& s) { s["disc_cover"]["coverage"] = "failed"; }},
      {"parameters", [](nlohmann::json& s) { s["parameters"]["field"]["k_goal"] = 99.0; }},
      {"warnings", [](nlohmann::json& s) { s["warnings"] = {"the map's yaw is ignored"}; }},
      {"min_clearance_robot_pair",
       [](nlohmann::json& s) {
         s["min_clearance_robot_pair"] = {-1, -1};
       }},
      {"lyapunov_max_excess", [](nlohmann::json& s) { s["lyapunov_max_excess"] = 0.5; }},
  };
  if (const auto it = kByPath.find(path); it != kByPath.end()) {
    it->second(j);
    return;
  }
  // Otherwise a scalar: a number moved, a count raised, a flag flipped.
  const auto dot = path.find('.');
  const auto bracket = path.find("[].");
  nlohmann::json* v = nullptr;
  if (bracket != std::string::npos) {
    v = &j[path.substr(0, bracket)][0][path.substr(bracket + 3)];
  } else if (dot != std::string::npos) {
    v = &j[path.substr(0, dot)][path.substr(dot + 1)];
  } else {
    v = &j[path];
  }
  if (v->is_boolean()) {
    *v = !v->get<bool>();
  } else if (v->is_number_integer()) {
    *v = v->get<long>() + 1;
  } else if (v->is_number()) {
    *v = v->get<double>() * 1.5 + 1e-3;
  } else if (v->is_array() && v->size() == 2) {
    (*v)[0] = (*v)[0].get<double>() + 0.25;
  } else {
    FAIL() << "no forgery for " << path << " = " << v->dump();
  }
}

TEST_F(SummaryClaims, EveryClaimKeyEditedAloneFailsTheVerdictItNames) {
  const fs::path genuine = runs_->path() / "run";
  ASSERT_TRUE(check_run(genuine).passed());
  std::size_t claims = 0;
  for (const SummaryKey& key : summary_keys()) {
    if (key.role != SummaryKeyRole::kClaim) continue;
    ++claims;
    test::TempDir copy;
    const fs::path dir = copy.path() / "run";
    fs::copy(genuine, dir, fs::copy_options::recursive);
    nlohmann::json s = parse_json_file((dir / "summary.json").string());
    forge(s, key.path);
    std::ofstream(dir / "summary.json") << s.dump(2) << "\n";
    rehash(dir);
    const RunCheckReport report = check_run(dir, test::without_proof());
    EXPECT_FALSE(report.all_hold_but("closed_loop.solution")) << key.path << " edited, and check passes";
    const bool named = std::any_of(report.verdicts.begin(), report.verdicts.end(),
                                   [&](const ClaimVerdict& v) { return v.claim == key.checked_by && !v.holds; });
    EXPECT_TRUE(named) << key.path << " edited, and verdict " << key.checked_by << " still holds";
  }
  EXPECT_GE(claims, 42U);  // (the summary's claim keys today: a guard against the list shrinking unnoticed)
}

// The arrival times, makespan and flowtime are claims like the others: the reader wants each, a number or null,
// so a summary written without them (or with a string there) is refused rather than read as "unknown".
TEST_F(SummaryClaims, TheReaderWantsTheArrivalTimesMakespanAndFlowtime) {
  const nlohmann::json genuine = parse_json_file((runs_->path() / "run" / "summary.json").string());
  const RunSummary read = run_summary_from_json(genuine, "summary.json");
  ASSERT_TRUE(read.makespan_s.has_value());
  EXPECT_EQ(*read.makespan_s, read.sim_time_s);
  ASSERT_TRUE(read.flowtime_s.has_value());
  double sum = 0.0;
  for (const RobotOutcome& r : read.robots) {
    ASSERT_TRUE(r.arrival_t_s.has_value());
    EXPECT_LE(*r.arrival_t_s, *read.makespan_s);
    sum += *r.arrival_t_s;
  }
  EXPECT_EQ(*read.flowtime_s, sum);
  EXPECT_EQ(to_json(read), genuine);
  const auto refused = [&](const std::function<void(nlohmann::json&)>& edit, const std::string& field) {
    nlohmann::json j = genuine;
    edit(j);
    try {
      (void)run_summary_from_json(j, "summary.json");
    } catch (const InputError& e) {
      return std::string(e.what()).find(field) != std::string::npos;
    }
    return false;
  };
  EXPECT_TRUE(refused([](nlohmann::json& j) { j.erase("makespan_s"); }, "makespan_s"));
  EXPECT_TRUE(refused([](nlohmann::json& j) { j.erase("flowtime_s"); }, "flowtime_s"));
  EXPECT_TRUE(refused([](nlohmann::json& j) { j["robots"][1].erase("arrival_t_s"); }, "robots[1].arrival_t_s"));
  EXPECT_TRUE(refused([](nlohmann::json& j) { j["makespan_s"] = "12 s"; }, "makespan_s"));
  EXPECT_TRUE(refused([](nlohmann::json& j) { j["robots"][0]["arrival_t_s"] = true; }, "robots[0].arrival_t_s"));
  // null is a value the reader takes (a run that did not succeed, a robot that never arrived).
  nlohmann::json nulls = genuine;
  nulls["makespan_s"] = nullptr;
  nulls["flowtime_s"] = nullptr;
  nulls["robots"][0]["arrival_t_s"] = nullptr;
  const RunSummary unknown = run_summary_from_json(nulls, "summary.json");
  EXPECT_FALSE(unknown.makespan_s || unknown.flowtime_s || unknown.robots[0].arrival_t_s);
  EXPECT_EQ(to_json(unknown), nulls);
}

TEST(MakespanFlowtime, OnlyASuccessHasThemAndTheFlowtimeWantsEveryArrival) {
  const std::vector<std::optional<double>> all{2.5, 1.0, 4.0};
  const MakespanFlowtime success = makespan_and_flowtime(RunStatus::kSuccess, 6.0, all);
  EXPECT_EQ(success.makespan_s, 6.0);  // the success's time, not the last first arrival (4.0)
  EXPECT_EQ(success.flowtime_s, 7.5);
  const MakespanFlowtime missing = makespan_and_flowtime(RunStatus::kSuccess, 6.0, {2.5, std::nullopt, 4.0});
  EXPECT_EQ(missing.makespan_s, 6.0);
  EXPECT_FALSE(missing.flowtime_s);
  for (const RunStatus status :
       {RunStatus::kDeadlock, RunStatus::kTimeout, RunStatus::kUnsafe, RunStatus::kIntegratorFailure}) {
    const MakespanFlowtime other = makespan_and_flowtime(status, 6.0, all);
    EXPECT_FALSE(other.makespan_s || other.flowtime_s) << to_string(status);
  }
}

TEST(ArrivalTimes, EachRobotsFirstArrivalEventAndNoneWithout) {
  const std::vector<MonitorEvent> events{
      {1.5, EventType::kArrival, {2}, 0.0, ""},
      {2.0, EventType::kDeadlock, {0, 1}, 0.01, ""},
      {3.0, EventType::kArrival, {0}, 0.0, ""},
      {4.0, EventType::kArrival, {2}, 0.0, ""},  // (a second one, which check refuses, does not move the first)
      {5.0, EventType::kMarginZero, {1}, 0.0, ""},
  };
  const std::vector<std::optional<double>> t = arrival_times(events, 3);
  ASSERT_EQ(t.size(), 3U);
  EXPECT_EQ(t[0], 3.0);
  EXPECT_FALSE(t[1]);
  EXPECT_EQ(t[2], 1.5);
}

}  // namespace
}  // namespace certnav
