// `certnav simulate` and `certnav check` end to end: the run directory's contract, determinism, every
// bundled scene, and a check that must fail on an edited trace.
#include "test_utilities/run_certnav.hpp"
#include "test_utilities/temp_dir.hpp"
#include "test_utilities/trace_text.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

namespace certnav {
namespace {

using test::run_certnav;
using test::TempDir;

using test::read_text;

nlohmann::json read_json(const std::filesystem::path& path) { return nlohmann::json::parse(read_text(path)); }

constexpr const char* kRoom = R"({
  "name": "room-with-pillar",
  "workspace": {"min": [0, 0], "max": [10, 6]},
  "obstacles": {"polygons": [{"outer": [[4.5, 2.5], [5.5, 2.5], [5.5, 3.5], [4.5, 3.5]]}]},
  "robots": [{"radius_m": 0.3, "start": [1.5, 3.0], "goal": [8.5, 3.2]},
             {"radius_m": 0.3, "start": [8.5, 1.0], "goal": [1.5, 1.2]}],
  "parameters": {"field": {"k_goal": 0.2}, "executive": {"timeout_s": 60}}
})";

TEST(SimulateCommand, WritesTheRunDirectoryAndCheckAgrees) {
  TempDir dir;
  const auto scene = dir.write("s.json", kRoom);
  const auto run = run_certnav({"simulate", scene.string(), "--out", (dir / "run").string(), "--seed", "3"});
  ASSERT_TRUE(run.exit_code == 0 || run.exit_code == 1) << run.output;
  const nlohmann::json s = read_json(dir / "run" / "summary.json");
  for (const char* key : {"status", "method", "seed", "robots", "sim_time_s", "wall_time_s", "planning_time_s",
                          "escapes", "min_clearance_obstacle_m", "min_clearance_robot_m", "lyapunov_violations",
                          "funnel_violations", "min_funnel_margin", "certificates", "versions", "parameters"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  EXPECT_EQ(s["method"], "field");
  EXPECT_EQ(s["seed"], 3);
  EXPECT_EQ(s["lyapunov_violations"], 0);
  EXPECT_EQ(s["safety_violations"], 0);
  EXPECT_GT(s["min_clearance_obstacle_m"].get<double>(), 0.0);
  EXPECT_TRUE(s["versions"].contains("sundials"));
  const auto trace = test::text_lines(dir / "run" / "trace.csv.gz");
  ASSERT_GE(trace.size(), 2U);
  EXPECT_EQ(trace[0], "t,phase,x0,y0,vx0,vy0,x1,y1,vx1,vy1");
  EXPECT_EQ(trace.size() - 1, s["trace"]["rows"].get<std::size_t>());
  EXPECT_EQ(s["trace"]["file"], "trace.csv.gz");
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "events.jsonl"));
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "scene.resolved.json"));
  const auto check = test::expect_check_sound((dir / "run").string(), s["status"] == "success");
  EXPECT_NE(check.exit_code, -100) << check.output;
}

// A summary.json without its wall-clock measurements (at any depth: the planner calls carry theirs).
nlohmann::json without_wall_times(nlohmann::json j) {
  if (j.is_object()) {
    for (const char* wall : {"wall_time_s", "integration_wall_time_s", "real_time_factor", "planning_time_s",
                             "rhs_wall_time_s", "rhs_cost_us"}) {
      j.erase(wall);
    }
    for (auto& [key, value] : j.items()) value = without_wall_times(value);
  } else if (j.is_array()) {
    for (auto& value : j) value = without_wall_times(value);
  }
  return j;
}

// Every file of two run directories, byte for byte, summary.json without its wall times.
void expect_same_run(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(a)) {
    if (!entry.is_regular_file()) continue;
    const auto relative = std::filesystem::relative(entry.path(), a);
    ASSERT_TRUE(std::filesystem::exists(b / relative)) << relative;
    if (relative == "summary.json") {
      EXPECT_EQ(without_wall_times(read_json(a / relative)).dump(), without_wall_times(read_json(b / relative)).dump());
    } else if (relative == "manifest.json") {  // every digest but the summary's (its wall times)
      nlohmann::json ma = read_json(a / relative), mb = read_json(b / relative);
      ma["outputs"].erase("summary.json");
      mb["outputs"].erase("summary.json");
      EXPECT_EQ(ma.dump(), mb.dump());
    } else {
      EXPECT_EQ(read_text(a / relative), read_text(b / relative)) << relative;
    }
    ++files;
  }
  EXPECT_GE(files, 4U);
}

TEST(SimulateCommand, SameSceneAndSeedGiveTheSameBytes) {
  TempDir dir;
  const auto scene = dir.write("s.json", kRoom);
  run_certnav({"simulate", scene.string(), "--out", (dir / "a").string()});
  run_certnav({"simulate", scene.string(), "--out", (dir / "b").string()});
  expect_same_run(dir / "a", dir / "b");
}

TEST(SimulateCommand, AHybridRunWithEscapesIsByteForByteRepeatable) {
  // Planner calls, certificates, trace and events: the same seed gives the same bytes.
  TempDir dir;
  const std::string scene = std::string(CERTNAV_SCENES_DIR) + "/scene1.json";
  for (const char* out : {"a", "b"}) {
    const auto run = run_certnav({"-q", "simulate", "--parameter-defaults", "2", scene, "--method", "hybrid",
                                  "--robots", "4", "--seed", "3", "--out", (dir / out).string()});
    ASSERT_EQ(run.exit_code, 0) << run.output;
  }
  ASSERT_TRUE(std::filesystem::exists(dir / "a" / "certificates" / "escape-000.json"))
      << "no escape: the test would show little";
  expect_same_run(dir / "a", dir / "b");
}

TEST(CheckCommand, FailsWhenTheTracePutsARobotIntoAWall) {
  TempDir dir;
  const auto scene = dir.write("s.json", kRoom);
  // (a plain trace.csv: check reads either)
  run_certnav({"simulate", scene.string(), "--out", (dir / "run").string(), "--plain-trace"});
  ASSERT_TRUE(std::filesystem::exists(dir / "run" / "trace.csv"));
  ASSERT_NE(test::expect_check_sound((dir / "run").string(), false).exit_code, -100);
  // Move robot 0 of row 5 into the pillar [4.5, 5.5] x [2.5, 3.5].
  std::istringstream in(read_text(dir / "run" / "trace.csv"));
  std::string line, edited;
  for (int row = 0; std::getline(in, line); ++row) {
    if (row == 5) {
      std::vector<std::string> cells;
      std::stringstream ss(line);
      for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
      cells[2] = "5.0";
      cells[3] = "3.0";
      line.clear();
      for (std::size_t k = 0; k < cells.size(); ++k) line += (k ? "," : "") + cells[k];
    }
    edited += line + "\n";
  }
  std::ofstream(dir / "run" / "trace.csv", std::ios::binary) << edited;
  const auto check = run_certnav({"check", (dir / "run").string()});
  EXPECT_EQ(check.exit_code, 1) << check.output;
  EXPECT_NE(check.output.find("safety.obstacles"), std::string::npos);
  EXPECT_NE(check.output.find("FAILS"), std::string::npos);
}

// The field's barriers see only obstacles: in a band whose long edges are no walls, two robots meeting
// head-on push each other across the workspace's edge. The run must say so (an event and a progress
// line, the first time for each robot; the run goes on as before) and check must fail its workspace claim.
TEST(SimulateCommand, ARobotPushedOutOfTheWorkspaceIsReportedAndCheckFailsTheRun) {
  TempDir dir;
  const auto scene = dir.write("band.json", R"({"format": "certnav-scene/1", "name": "band",
    "workspace": {"min": [0, 1.6], "max": [10, 2.4]},
    "obstacles": {"polygons": [], "circles": [{"center": [5, 5], "radius_m": 0.5}]},
    "robots": [{"radius_m": 0.2, "start": [1, 2.05], "goal": [9, 2.05]}, {"radius_m": 0.2, "start": [9, 1.95], "goal": [1, 1.95]}]})");
  const auto run = run_certnav({"simulate", scene.string(), "--method", "field", "--out", (dir / "run").string()});
  EXPECT_NE(run.output.find("leaves the workspace"), std::string::npos) << run.output;
  // said before the run: the free space reaches the workspace's edge, and how to give it walls
  EXPECT_NE(run.output.find("the free space reaches the workspace's edge"), std::string::npos) << run.output;
  std::vector<int> left;
  std::istringstream events(read_text(dir / "run" / "events.jsonl"));
  for (std::string line; std::getline(events, line);) {
    const auto e = nlohmann::json::parse(line);
    if (e["type"] == "left_workspace") left.push_back(e["robots"][0].get<int>());
  }
  ASSERT_FALSE(left.empty());
  EXPECT_LE(left.size(), 2U);  // once per robot at most
  if (left.size() == 2) {
    EXPECT_NE(left[0], left[1]);
  }
  const auto check = run_certnav({"check", (dir / "run").string()});
  EXPECT_EQ(check.exit_code, 1) << check.output;
  bool workspace_fails = false;
  std::istringstream lines(check.output);
  for (std::string line; std::getline(lines, line);) {
    workspace_fails = workspace_fails || (line.rfind("workspace ", 0) == 0 && line.find("FAILS") != std::string::npos);
  }
  EXPECT_TRUE(workspace_fails) << check.output;
}

TEST(SimulateCommand, WorkspaceWallsKeepTheRobotsInsideTheBox) {
  // The band above with "walls": true: a frame outside the box becomes an obstacle, whose barriers the
  // field sees. The same head-on robots now stop in the band (a deadlock of the field), inside the box.
  TempDir dir;
  const auto scene = dir.write("band.json", R"({"format": "certnav-scene/1", "name": "band",
    "workspace": {"min": [0, 1.6], "max": [10, 2.4], "walls": true},
    "obstacles": {"polygons": [], "circles": [{"center": [5, 5], "radius_m": 0.5}]},
    "robots": [{"radius_m": 0.2, "start": [1, 2.05], "goal": [9, 2.05]}, {"radius_m": 0.2, "start": [9, 1.95], "goal": [1, 1.95]}]})");
  const auto run = run_certnav({"simulate", scene.string(), "--method", "field", "--out", (dir / "run").string()});
  EXPECT_EQ(run.output.find("the free space reaches the workspace's edge"), std::string::npos) << run.output;
  EXPECT_EQ(run.output.find("leaves the workspace"), std::string::npos) << run.output;
  EXPECT_EQ(read_text(dir / "run" / "events.jsonl").find("left_workspace"), std::string::npos);
  // the walls are written out as the polygon they are (a resolved scene re-read has no second frame)
  const nlohmann::json resolved = read_json(dir / "run" / "scene.resolved.json");
  ASSERT_EQ(resolved["obstacles"]["polygons"].size(), 1U);
  EXPECT_EQ(resolved["obstacles"]["polygons"][0]["holes"].size(), 1U);
  EXPECT_FALSE(resolved["workspace"].contains("walls"));
  const auto check = run_certnav({"check", (dir / "run").string(), "--rerun"});
  bool workspace_holds = false;
  std::istringstream lines(check.output);
  for (std::string line; std::getline(lines, line);) {
    workspace_holds = workspace_holds || (line.rfind("workspace ", 0) == 0 && line.find("holds") != std::string::npos);
  }
  EXPECT_TRUE(workspace_holds) << check.output;
  EXPECT_NE(check.output.find("every claim holds"), std::string::npos) << check.output;
  EXPECT_NE(check.output.find("the run did not reach its goals (status deadlock)"), std::string::npos)
      << check.output;  // (a deadlock: exit 1)
  EXPECT_EQ(check.exit_code, 1);
  // "walls" must be true or false
  const auto bad = dir.write("bad.json", R"({"workspace": {"min": [0, 0], "max": [4, 4], "walls": "yes"}})");
  const auto refused = run_certnav({"scene", "check", bad.string()});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.output.find("workspace.walls"), std::string::npos) << refused.output;
}

TEST(CheckCommand, FailsWhenTheSummaryOverstatesTheClearance) {
  TempDir dir;
  const auto scene = dir.write("s.json", kRoom);
  run_certnav({"simulate", scene.string(), "--out", (dir / "run").string()});
  nlohmann::json s = read_json(dir / "run" / "summary.json");
  s["min_clearance_obstacle_m"] = s["min_clearance_obstacle_m"].get<double>() + 0.01;
  std::ofstream(dir / "run" / "summary.json") << s.dump(2);
  const auto check = run_certnav({"check", (dir / "run").string()});
  EXPECT_EQ(check.exit_code, 1) << check.output;
  EXPECT_NE(check.output.find("summary.min_clearance_obstacle_m"), std::string::npos);
}

TEST(SimulateCommand, BadInput) {
  TempDir dir;
  const auto scene = dir.write("s.json", kRoom);
  EXPECT_EQ(run_certnav({"simulate", scene.string(), "--method", "teleport", "--out", (dir / "x").string()}).exit_code,
            2);
  EXPECT_EQ(run_certnav({"simulate", scene.string(), "--method", "centralized", "--planner", "prm", "--out",
                         (dir / "x").string()})
                .exit_code,
            2);
  EXPECT_EQ(
      run_certnav({"simulate", scene.string(), "--planning-budget", "0", "--out", (dir / "x").string()}).exit_code, 2);
  EXPECT_EQ(run_certnav({"simulate", scene.string(), "--robots", "9", "--out", (dir / "x").string()}).exit_code, 2);
  EXPECT_EQ(run_certnav({"simulate", scene.string(), "--timeout", "-1", "--out", (dir / "x").string()}).exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "x" / "summary.json"));
  EXPECT_EQ(run_certnav({"check", (dir / "nothing-here").string()}).exit_code, 2);
}

TEST(SimulateCommand, ARouteGridTooFineForTheWorkspaceIsBadInput) {
  // 1 µm cells on Scene 1 would need ~1e14 of them: refused before anything runs, naming the field.
  TempDir dir;
  nlohmann::json scene = nlohmann::json::parse(read_text(std::string(CERTNAV_SCENES_DIR) + "/scene1.json"));
  scene["parameters"]["executive"]["route_cell_m"] = 1e-6;
  const auto file = dir.write("fine.json", scene.dump());
  const auto run =
      run_certnav({"simulate", file.string(), "--robots", "4", "--method", "hybrid", "--out", (dir / "run").string()});
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("parameters.executive.route_cell_m"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("fine.json"), std::string::npos) << run.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "run" / "summary.json"));
  // 0 turns the routes off: the run works (Euclidean order and judgement only).
  scene["parameters"]["executive"]["route_cell_m"] = 0;
  const auto off = dir.write("off.json", scene.dump());
  const auto plain =
      run_certnav({"simulate", off.string(), "--robots", "4", "--method", "hybrid", "--out", (dir / "plain").string()});
  EXPECT_EQ(plain.exit_code, 0) << plain.output;
}

// Scene 1 with 4 robots: a symmetric deadlock for the field, solved by the hybrid executive with
// certified escapes, which `certnav check` re-verifies; an edited certificate makes it fail.
TEST(HybridRun, SolvesScene1WithCertifiedEscapesAndCheckReverifiesThem) {
  TempDir dir;
  const std::string scene = std::string(CERTNAV_SCENES_DIR) + "/scene1.json";
  const auto run =
      run_certnav({"simulate", scene, "--robots", "4", "--method", "hybrid", "--out", (dir / "run").string()});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json s = read_json(dir / "run" / "summary.json");
  EXPECT_EQ(s["status"], "success");
  EXPECT_GE(s["escapes"].get<int>(), 1);
  EXPECT_EQ(s["funnel_violations"], 0);
  EXPECT_GT(s["min_funnel_margin"].get<double>(), 0.0);
  EXPECT_EQ(s["safety_violations"], 0);
  for (const auto& call : s["planner_calls"]) {
    if (!call["executed"].get<bool>()) continue;
    EXPECT_EQ(read_json(dir / "run" / call["certificate"].get<std::string>())["verdict"], "certified");
  }
  const auto check = run_certnav({"check", (dir / "run").string()});
  ASSERT_EQ(check.exit_code, 0) << check.output;
  EXPECT_NE(check.output.find("escapes.executed"), std::string::npos);
  // Move a certified path's first vertex onto the central obstacle: the re-check must refuse it.
  const std::string first = s["certificates"][0].get<std::string>();
  nlohmann::json cert = read_json(dir / "run" / first);
  cert["path"][0][0] = nlohmann::json::array({"0.0", "0.0"});
  std::ofstream(dir / "run" / first) << cert.dump(2);
  const auto bad = run_certnav({"check", (dir / "run").string()});
  EXPECT_EQ(bad.exit_code, 1) << bad.output;
  EXPECT_NE(bad.output.find(first), std::string::npos);
}

// The centralized baseline: one certified plan for all robots from the start, tracked with PPC, with
// each planner; `certnav check` re-verifies its certificate. With a budget too small for any plan it
// fails as a time-out (exit 1), having moved no robot.
TEST(CentralizedRun, SolvesScene1WithFourRobotsWithEitherPlanner) {
  const std::string scene = std::string(CERTNAV_SCENES_DIR) + "/scene1.json";
  for (const char* planner : {"est", "rrt-connect"}) {
    TempDir dir;
    const auto run = run_certnav({"simulate", scene, "--robots", "4", "--method", "centralized", "--planner", planner,
                                  "--out", (dir / "run").string()});
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const nlohmann::json s = read_json(dir / "run" / "summary.json");
    EXPECT_EQ(s["method"], "centralized");
    EXPECT_EQ(s["planner"], planner);
    EXPECT_EQ(s["escapes"], 1);
    ASSERT_EQ(s["planner_calls"].size(), 1U);
    EXPECT_EQ(s["planner_calls"][0]["robots"].size(), 4U);
    EXPECT_EQ(read_json(dir / "run" / s["certificates"][0].get<std::string>())["verdict"], "certified");
    const auto check = run_certnav({"check", (dir / "run").string()});
    EXPECT_EQ(check.exit_code, 0) << check.output;
  }
  TempDir dir;
  const auto starved = run_certnav({"simulate", scene, "--robots", "12", "--method", "centralized", "--planning-budget",
                                    "0.0001", "--out", (dir / "run").string()});
  EXPECT_EQ(starved.exit_code, 1) << starved.output;
  const nlohmann::json s = read_json(dir / "run" / "summary.json");
  EXPECT_EQ(s["status"], "timeout");
  EXPECT_EQ(s["escapes"], 0);
  EXPECT_EQ(s["sim_time_s"], 0.0);
}

TEST(HybridRun, RefusesAFunnelWiderThanMinClearance) {
  TempDir dir;
  std::string text = read_text(std::string(CERTNAV_SCENES_DIR) + "/scene1.json");
  nlohmann::json scene = nlohmann::json::parse(text);
  scene["parameters"] = {{"ppc", {{"rho_m", 0.1}}}};
  const auto file = dir.write("wide.json", scene.dump());
  const auto run =
      run_certnav({"simulate", file.string(), "--robots", "4", "--method", "hybrid", "--out", (dir / "run").string()});
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("parameters.ppc.rho_m"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "run" / "summary.json"));
}

// Every bundled scene runs to success or a detected deadlock under the paper's disturbance, with zero
// safety, Lyapunov and disturbance violations, and the offline check agrees.
class BundledRun : public ::testing::TestWithParam<std::pair<const char*, const char*>> {};

TEST_P(BundledRun, EndsCleanlyAndCheckAgrees) {
  TempDir dir;
  const auto [name, robots] = GetParam();
  const std::string scene = std::string(CERTNAV_SCENES_DIR) + "/" + name;
  const auto run = run_certnav({"simulate", scene, "--robots", robots, "--out", (dir / "run").string()});
  ASSERT_TRUE(run.exit_code == 0 || run.exit_code == 1) << run.output;
  const nlohmann::json s = read_json(dir / "run" / "summary.json");
  EXPECT_TRUE(s["status"] == "success" || s["status"] == "deadlock") << s["status"];
  EXPECT_EQ(s["safety_violations"], 0);
  EXPECT_EQ(s["lyapunov_violations"], 0);
  EXPECT_EQ(s["disturbance_violations"], 0);
  const auto check = test::expect_check_sound((dir / "run").string(), s["status"] == "success");
  EXPECT_NE(check.exit_code, -100) << check.output;
}

INSTANTIATE_TEST_SUITE_P(Scenes, BundledRun,
                         ::testing::Values(std::pair{"scene1.json", "4"}, std::pair{"scene1.json", "12"},
                                           std::pair{"willow-garage.json", "5"}, std::pair{"mit-building31.json", "5"},
                                           std::pair{"mit-stata-basement.json", "5"},
                                           std::pair{"ut-gdc-3ne.json", "15"}));

}  // namespace
}  // namespace certnav

namespace certnav {
namespace {

TEST(SimulateCommand, AFieldRunOverAHybridRunLeavesNothingOfTheHybridRun) {
  TempDir dir;
  const std::string scene = std::string(CERTNAV_SCENES_DIR) + "/scene1.json";
  const std::string out = (dir / "run").string();
  ASSERT_EQ(run_certnav({"-q", "simulate", "--parameter-defaults", "2", scene, "--method", "hybrid", "--robots", "4",
                         "--seed", "3", "--out", out})
                .exit_code,
            0);
  ASSERT_TRUE(std::filesystem::exists(dir / "run" / "certificates" / "escape-000.json"));
  const auto field = run_certnav({"-q", "simulate", "--parameter-defaults", "2", scene, "--method", "field", "--robots",
                                  "4", "--out", out, "--plain-trace"});
  ASSERT_TRUE(field.exit_code == 0 || field.exit_code == 1) << field.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "run" / "certificates"));
  EXPECT_FALSE(std::filesystem::exists(dir / "run" / "trace.csv.gz"));
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "trace.csv"));
  // check lists any file that is not the run's; there is none
  const auto check = run_certnav({"check", out});
  EXPECT_NE(check.output.find("manifest.outputs"), std::string::npos) << check.output;
  EXPECT_EQ(check.output.find("not the run's"), std::string::npos) << check.output;
}

TEST(SimulateCommand, AnOutputDirectoryHoldingOtherFilesIsRefusedBeforeAnyWork) {
  TempDir dir;
  const std::string scene = std::string(CERTNAV_SCENES_DIR) + "/scene1.json";
  const auto notes = dir.write("mine/notes.txt", "my notes\n");
  const auto r = run_certnav({"-q", "simulate", scene, "--robots", "4", "--out", (dir / "mine").string()});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("notes.txt"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--out"), std::string::npos) << r.output;
  EXPECT_EQ(read_text(notes), "my notes\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "mine" / "summary.json"));
  const auto file = run_certnav({"-q", "simulate", scene, "--robots", "4", "--out", notes.string()});
  EXPECT_EQ(file.exit_code, 2) << file.output;
  EXPECT_EQ(read_text(notes), "my notes\n");
}

}  // namespace
}  // namespace certnav

namespace certnav {
namespace {

TEST(SimulateCommand, TheResolvedSceneIsAValidSceneThatGivesTheSameRun) {
  TempDir dir;
  const std::string scene = std::string(CERTNAV_SCENES_DIR) + "/scene1.json";
  ASSERT_EQ(run_certnav({"-q", "simulate", scene, "--method", "hybrid", "--robots", "4", "--seed", "3", "--out",
                         (dir / "a").string()})
                .exit_code,
            0);
  const std::string resolved = (dir / "a" / "scene.resolved.json").string();
  const auto check = run_certnav({"scene", "check", resolved});
  EXPECT_EQ(check.exit_code, 0) << check.output;
  ASSERT_EQ(
      run_certnav({"-q", "simulate", resolved, "--method", "hybrid", "--seed", "3", "--out", (dir / "b").string()})
          .exit_code,
      0);
  for (const char* file : {"trace.csv.gz", "events.jsonl", "scene.resolved.json", "certificates/escape-000.json"}) {
    EXPECT_EQ(read_text(dir / "a" / file), read_text(dir / "b" / file)) << file;
  }
  EXPECT_EQ(without_wall_times(read_json(dir / "a" / "summary.json")).dump(),
            without_wall_times(read_json(dir / "b" / "summary.json")).dump());
}

TEST(SimulateCommand, NumbersInOptionErrorsReadForPeople) {
  const std::string scene = std::string(CERTNAV_SCENES_DIR) + "/scene1.json";
  const auto zero = run_certnav({"simulate", scene, "--robots", "0"});
  EXPECT_EQ(zero.exit_code, 2) << zero.output;
  EXPECT_NE(zero.output.find("a whole number >= 1"), std::string::npos) << zero.output;
  const auto bench = run_certnav({"bench", "--robots", "0"});
  EXPECT_EQ(bench.exit_code, 2) << bench.output;
  EXPECT_NE(bench.output.find("a whole number >= 1, got 0"), std::string::npos) << bench.output;
  EXPECT_EQ(bench.output.find("e-308"), std::string::npos) << bench.output;
  const auto help = run_certnav({"help", "simulate"});
  EXPECT_EQ(help.exit_code, 0) << help.output;
  EXPECT_NE(help.output.find("--planning-budget"), std::string::npos) << help.output;
  // The one exit-code contract (DESIGN §5), as --help states it: a safe deadlock is a 1.
  const auto top = run_certnav({"--help"});
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_NE(top.output.find("a safe deadlock too"), std::string::npos) << top.output;
  EXPECT_NE(top.output.find("Usage: certnav [OPTIONS] SUBCOMMAND"), std::string::npos) << top.output;
  TempDir dir;
  const auto deadlock =
      run_certnav({"-q", "simulate", scene, "--robots", "4", "--method", "field", "--out", (dir / "run").string()});
  EXPECT_EQ(deadlock.exit_code, 1) << deadlock.output;
}

}  // namespace
}  // namespace certnav
