// End-to-end tests of `certnav falsify`: the must-find cases (each asserts that a violation is found
// within the budget), the certified defaults (none found, the worst margin reported), determinism, bad
// input, and the worst case as a run directory that `certnav check` verifies from its recorded inputs.
#include "test_utilities/falsify_runs.hpp"
#include "test_utilities/run_certnav.hpp"
#include "test_utilities/temp_dir.hpp"

#include "certnav/lib/file_digest.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace certnav::test {
namespace {

namespace fs = std::filesystem;

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_json(const fs::path& path, const nlohmann::json& j) { std::ofstream(path) << j.dump(2) << "\n"; }

// Every searched run kept the assumption ‖f_i‖ ≤ λ‖v_i‖ (the disturbance monitor's count is 0).
void expect_all_admissible(const fs::path& out) {
  std::ifstream in(out / "runs.jsonl");
  std::string line;
  std::size_t lines = 0;
  for (; std::getline(in, line); ++lines) EXPECT_TRUE(nlohmann::json::parse(line).at("admissible").get<bool>()) << line;
  EXPECT_GT(lines, 0U);
}

TEST(FalsifyCommand, FindsThePrintedLawsLyapunovViolation) {
  TempDir dir;
  const RunResult r =
      falsify((dir.path() / "f").string(), {"--robots", "1", "--method", "field", "--law", "printed", "--objective",
                                            "lyapunov", "--budget-runs", "4", "--timeout", "20"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("violation found"), std::string::npos) << r.output;
  const nlohmann::json s = read_json(dir.path() / "f" / "falsify.json");
  EXPECT_TRUE(s.at("violation").get<bool>());
  EXPECT_LT(s.at("worst").at("margin").get<double>(), 0.0);
  expect_all_admissible(dir.path() / "f");
  // the worst case re-checks as an ordinary run: every claim recomputed, the Lyapunov ones failing
  const RunResult check = run_certnav({"check", (dir.path() / "f" / "worst").string()});
  EXPECT_EQ(check.exit_code, 1) << check.output;
  EXPECT_NE(check.output.find("summary.lyapunov"), std::string::npos) << check.output;
}

TEST(FalsifyCommand, FindsARunawayTheMonitorsCannotProveSafeWhenLambdaExceedsWhatTheGainsTolerate) {
  // λ = 25 > k_v = 10: ė_v = −k_v e_v + f grows under a constant push along the velocity; on the open Scene 1
  // a robot so pushed leaves the box and runs away until the safety monitor can no longer prove a clearance
  TempDir dir;
  const RunResult r =
      falsify((dir.path() / "f").string(), {"--robots", "4", "--method", "field", "--lambda", "25", "--harmonics", "0",
                                            "--budget-runs", "12", "--timeout", "60"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const nlohmann::json s = read_json(dir.path() / "f" / "falsify.json");
  EXPECT_TRUE(s.at("violation").get<bool>());
  EXPECT_EQ(s.at("worst").at("status"), "unsafe");
  expect_all_admissible(dir.path() / "f");
  const nlohmann::json worst = read_json(dir.path() / "f" / "worst" / "summary.json");
  EXPECT_GT(worst.at("safety_violations").get<long>(), 0);
  EXPECT_EQ(worst.at("disturbance_violations").get<long>(), 0);  // the input was admissible: the law failed
}

TEST(FalsifyCommand, FindsARobotPushedOutOfTheOpenWorkspaceSoonerThanRandomSearchAndNoneWhenItHasWalls) {
  // λ = 9.5 < k_v = 10, admissible: the field does not see Scene 1's box (no walls), and a push near full
  // strength in some directions carries a robot across its edge, which check's workspace claim fails. The
  // extremal half of the exploration puts its pushes there; uniform random search finds none in 20 runs.
  // (Scene 1 with the paper's gains, k_goal = 0.01 unbounded: under today's stronger goal pull a robot pushed
  // towards the box's edge leaves it so readily that uniform random search finds it at once too.)
  TempDir dir;
  nlohmann::json paper = read_json(kFalsifyScene);
  paper["parameters"]["field"]["k_goal"] = 0.01;
  paper["parameters"]["field"]["goal_speed_m_s"] = 0.0;
  write_json(dir.path() / "paper.json", paper);
  const auto falsify = [&](const std::string& out, const std::vector<std::string>& more) {
    std::vector<std::string> all{"-q", "falsify", (dir.path() / "paper.json").string(), "--out", out};
    all.insert(all.end(), more.begin(), more.end());
    return run_certnav(all);
  };
  const std::vector<std::string> args{"--robots",    "2", "--method",      "field", "--lambda",  "9.5",
                                      "--harmonics", "0", "--budget-runs", "20",    "--timeout", "60",
                                      "--seed",      "1"};
  const RunResult r = falsify((dir.path() / "f").string(), args);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("left the workspace"), std::string::npos) << r.output;
  expect_all_admissible(dir.path() / "f");
  const nlohmann::json s = read_json(dir.path() / "f" / "falsify.json");
  EXPECT_GT(s.at("worst").at("left_workspace").get<int>(), 0);
  EXPECT_GT(s.at("worst").at("margin").get<double>(), 0.0);  // no collision: the exit alone is the violation
  EXPECT_NE(read_text(dir.path() / "f" / "worst" / "events.jsonl").find("left_workspace"), std::string::npos);
  const RunResult check = run_certnav({"check", (dir.path() / "f" / "worst").string()});
  EXPECT_EQ(check.exit_code, 1) << check.output;
  EXPECT_NE(check.output.find("workspace"), std::string::npos) << check.output;
  std::vector<std::string> random = args;
  random.insert(random.end(), {"--search", "random"});
  falsify((dir.path() / "r").string(), random);
  EXPECT_LE(runs_to_violation(dir.path() / "f"), 20U);
  EXPECT_LT(runs_to_violation(dir.path() / "f"), runs_to_violation(dir.path() / "r"));

  // the same search on Scene 1 with walls round its box: the barriers keep every robot inside
  nlohmann::json walled = paper;
  walled["workspace"]["walls"] = true;
  write_json(dir.path() / "walled.json", walled);
  std::vector<std::string> on_walled{"-q", "falsify", (dir.path() / "walled.json").string(), "--out",
                                     (dir.path() / "w").string()};
  on_walled.insert(on_walled.end(), args.begin(), args.end());
  const RunResult w = run_certnav(on_walled);
  EXPECT_EQ(w.exit_code, 0) << w.output;
  EXPECT_NE(w.output.find("no violation in 20 runs"), std::string::npos) << w.output;
  EXPECT_EQ(read_json(dir.path() / "w" / "falsify.json").at("worst").at("left_workspace"), 0);
}

TEST(FalsifyCommand, StressModeIsLabelledAndBreaksTheAssumptionItDeclares) {
  TempDir dir;
  const RunResult r =
      falsify((dir.path() / "f").string(), {"--robots", "1", "--method", "field", "--objective", "lyapunov", "--stress",
                                            "4", "--budget-runs", "4", "--timeout", "20"});
  EXPECT_NE(r.output.find("STRESS (inadmissible inputs"), std::string::npos) << r.output;
  EXPECT_EQ(read_json(dir.path() / "f" / "falsify.json").at("mode"), "stress");
}

TEST(FalsifyCommand, CertifiedDefaultsOnScene1ReportNoViolationAndTheWorstMargin) {
  TempDir dir;
  const RunResult r = falsify((dir.path() / "f").string(),
                              {"--robots", "2", "--method", "field", "--budget-runs", "6", "--timeout", "60"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("no violation in 6 runs, worst clearance margin"), std::string::npos) << r.output;
  // One numbering: the progress lines number runs from 0, as the result line and runs.jsonl do.
  const RunResult loud =
      test::run_certnav({"falsify", kFalsifyScene, "--out", (dir.path() / "loud").string(), "--robots", "2", "--method",
                         "field", "--budget-runs", "6", "--timeout", "60"});
  EXPECT_NE(loud.output.find("run 0 (1 of 6, "), std::string::npos) << loud.output;
  EXPECT_NE(loud.output.find("run 5 (6 of 6, "), std::string::npos) << loud.output;
  EXPECT_EQ(loud.output.find("run 6 "), std::string::npos) << loud.output;
  const nlohmann::json s = read_json(dir.path() / "f" / "falsify.json");
  EXPECT_FALSE(s.at("violation").get<bool>());
  EXPECT_EQ(s.at("runs"), 6);
  EXPECT_GT(s.at("worst").at("margin").get<double>(), 0.0);
  expect_all_admissible(dir.path() / "f");
}

TEST(FalsifyCommand, TheSameSeedGivesTheSameBytes) {
  TempDir dir;
  const std::vector<std::string> args{"--robots", "2",         "--method", "field",  "--budget-runs",
                                      "3",        "--timeout", "30",       "--seed", "5"};
  ASSERT_EQ(falsify((dir.path() / "a").string(), args).exit_code, 0);
  std::vector<std::string> one_job = args;
  one_job.insert(one_job.end(), {"--jobs", "1"});
  ASSERT_EQ(falsify((dir.path() / "b").string(), one_job).exit_code, 0);
  for (const char* file : {"runs.jsonl", "scenes/run-0000.json", "scenes/run-0002.json", "worst/trace.csv.gz",
                           "worst/events.jsonl", "worst/scene.resolved.json"}) {
    EXPECT_EQ(read_bytes(dir.path() / "a" / file), read_bytes(dir.path() / "b" / file)) << file;
  }
  nlohmann::json a = read_json(dir.path() / "a" / "falsify.json"), b = read_json(dir.path() / "b" / "falsify.json");
  a.erase("wall_time_s");
  b.erase("wall_time_s");
  EXPECT_EQ(a, b);
}

TEST(FalsifyCommand, BadInputIsRefusedWithTheFieldNamed) {
  TempDir dir;
  const std::string out = (dir.path() / "f").string();
  RunResult r = falsify(out, {"--method", "field", "--objective", "funnel"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--objective"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));  // nothing written
  r = falsify(out, {"--budget-runs", "0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--budget-runs"), std::string::npos) << r.output;
  r = falsify(out, {"--lambda", "0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("parameters.disturbance.lambda"), std::string::npos) << r.output;
  fs::create_directories(dir.path() / "other");
  std::ofstream(dir.path() / "other" / "notes.txt") << "mine\n";
  r = falsify((dir.path() / "other").string(), {});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--out"), std::string::npos) << r.output;
}

TEST(FalsifyCommand, CheckRecomputesTheSearchedDisturbanceAndCatchesATamperedCoefficient) {
  TempDir dir;
  const fs::path out = dir.path() / "f";
  ASSERT_EQ(
      falsify(out.string(), {"--robots", "2", "--method", "field", "--budget-runs", "2", "--timeout", "30"}).exit_code,
      0);
  const fs::path worst = out / "worst";
  const bool succeeded = read_json(worst / "summary.json").at("status") == "success";
  EXPECT_EQ(expect_check_sound(worst.string(), succeeded).exit_code, succeeded ? 0 : 1);
  // an editor changes the recorded coefficient in the scene and its resolved copy and re-hashes both:
  // the replay recomputes f_i from them, and the trace no longer solves that closed loop
  const std::size_t run = read_json(out / "falsify.json").at("worst").at("run").get<std::size_t>();
  const fs::path scene = out / "scenes" / ("run-000" + std::to_string(run) + ".json");
  nlohmann::json s = read_json(scene), resolved = read_json(worst / "scene.resolved.json");
  s["parameters"]["disturbance"]["harmonics"][0][0]["a"][0] = 0.45;
  resolved["parameters"]["disturbance"]["harmonics"][0][0]["a"][0] = 0.45;
  write_json(scene, s);
  write_json(worst / "scene.resolved.json", resolved);
  nlohmann::json manifest = read_json(worst / "manifest.json");
  for (auto& input : manifest["inputs"]) {
    if (input["role"] == "scene") input["sha256"] = *file_sha256(scene);
  }
  manifest["outputs"]["scene.resolved.json"] = *file_sha256(worst / "scene.resolved.json");
  write_json(worst / "manifest.json", manifest);
  const RunResult check = run_certnav({"check", worst.string()});
  EXPECT_EQ(check.exit_code, 1) << check.output;
  EXPECT_NE(check.output.find("FAILED"), std::string::npos) << check.output;
}

}  // namespace
}  // namespace certnav::test
