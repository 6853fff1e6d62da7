// `--planner` of the hybrid: the portfolio (the default) plans a junction's crossing as one cluster and a
// robot stuck on a wall alone along its route,
// the paper's EST schedule stays what it was (its manifests name no planner, as before the choice
// existed, and `check --rerun` reproduces them), and the choices are bad input where they do not apply.
// (Their checks leave the closed-loop proof out, `--skip-proof`: these runs are long, and the proof has its
// own tests; CheckTamper.TheUntouchedRunPasses proves a portfolio run.)
#include "test_utilities/run_certnav.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace certnav {
namespace {

using test::run_certnav;
using test::TempDir;

nlohmann::json read_json(const std::filesystem::path& path) { return nlohmann::json::parse(test::read_text(path)); }

const std::string kTight = std::string(CERTNAV_SCENES_DIR) + "/tight/";

// The hybrid's run of the tight scene `scene` (with `more` options) into `out`, which must succeed: its summary,
// null where the run itself failed.
nlohmann::json successful_hybrid_run(const std::filesystem::path& out, const std::string& scene,
                                     std::vector<std::string> more = {}) {
  std::vector<std::string> args{"-q", "simulate", kTight + scene, "--method", "hybrid", "--out", out.string()};
  args.insert(args.end(), more.begin(), more.end());
  const auto run = run_certnav(args);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  if (run.exit_code != 0) return nullptr;
  nlohmann::json s = read_json(out / "summary.json");
  EXPECT_EQ(s["status"], "success");
  return s;
}

TEST(EscapePlannerChoice, ThePortfolioUntiesAJunctionsKnotByMakingWayForOneRobot) {
  TempDir dir;
  const auto run = run_certnav(
      {"-q", "simulate", kTight + "junction-4.json", "--method", "hybrid", "--out", (dir / "run").string()});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json s = read_json(dir / "run" / "summary.json");
  EXPECT_EQ(s["planner"], "portfolio");
  EXPECT_EQ(read_json(dir / "run" / "manifest.json")["invocation"]["planner"], "portfolio");
  // The four robots knot in the middle: every robot's route passes the three others, no robot alone
  // gets through; the three in one robot's way step aside in turn, and it passes (no sampling).
  nlohmann::json first;
  for (const auto& call : s["planner_calls"]) {
    if (call["executed"].get<bool>() && first.is_null()) first = call;
  }
  ASSERT_FALSE(first.is_null());
  EXPECT_EQ(first["planner"], "make-way");
  EXPECT_EQ(first["robots"].size(), 4U);
  EXPECT_TRUE(first["status"] == "make-way" || first["status"] == "make-way (the robots in the way stay aside)" ||
              first["status"] == "make-way (the robots in the way come back short of the barriers)")
      << first;
  // The checker recomputes the run, the portfolio's invocation included.
  const auto check = run_certnav({"check", "--skip-proof", (dir / "run").string(), "--rerun"});
  EXPECT_TRUE(test::holds_but_the_proof(check)) << check.output;
}

TEST(EscapePlannerChoice, InALaneWithNoPlaceAsideTheRobotsInTheWaySideStepAndThePasserGoesRoundThem) {
  // zigzag-6: robots parked in 1 m lanes (their goals) and others crossing: where no place off a passer's
  // route by the whole clearance is within reach, the robots in the way squeeze towards a wall and the
  // passer goes round them. (Seed 2 and the paper's gains, edition 2 of the defaults: whether the robots meet
  // where no place is aside depends on the run's disturbance, its integration and the goals' pull; of seeds 1-7
  // at rtol 1e-9, 2 and 4 do, and the others are untied by the portfolio's other plans. Under today's gains
  // the field brings them past one another sooner, and none of seeds 1-8 needs a side-step.)
  TempDir dir;
  const auto run = run_certnav({"-q", "simulate", "--parameter-defaults", "2", kTight + "zigzag-6.json", "--method",
                                "hybrid", "--seed", "2", "--out", (dir / "run").string()});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json s = read_json(dir / "run" / "summary.json");
  std::size_t side_steps = 0;
  for (const auto& call : s["planner_calls"]) {
    const auto status = call["status"].get<std::string>();
    if (call["executed"].get<bool>() && call["planner"] == "make-way" && status.rfind("side-steps: make-way", 0) == 0)
      ++side_steps;
  }
  EXPECT_GE(side_steps, 1U) << s["planner_calls"];
  const auto check = run_certnav({"check", "--skip-proof", (dir / "run").string()});
  EXPECT_TRUE(test::holds_but_the_proof(check)) << check.output;
}

TEST(EscapePlannerChoice, ARobotStuckOnAWallAloneFollowsItsRouteAndCheckRecomputesTheRun) {
  // The field drives the robot straight at the wall between it and its goal (a local minimum of the walls
  // alone: no other robot on its way); the portfolio's route escape takes it round the wall's end.
  TempDir dir;
  const nlohmann::json scene = {
      {"format", "certnav-scene/1"},
      {"name", "wall"},
      {"workspace", {{"min", {0.0, 0.0}}, {"max", {20.0, 10.0}}}},
      {"obstacles",
       {{"circles", nlohmann::json::array()},
        {"polygons",
         {{{"outer", {{9.5, 0.0}, {10.5, 0.0}, {10.5, 8.0}, {9.5, 8.0}}}, {"holes", nlohmann::json::array()}}}}}},
      {"robots",
       {{{"radius_m", 0.2}, {"start", {7.0, 2.0}}, {"goal", {13.0, 2.0}}},
        {{"radius_m", 0.2}, {"start", {2.0, 8.0}}, {"goal", {2.0, 8.0}}}}}};  // (robot 1 stays put)
  const auto file = dir.write("wall.json", scene.dump());
  const auto run =
      run_certnav({"-q", "simulate", file.string(), "--method", "hybrid", "--out", (dir / "run").string()});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json s = read_json(dir / "run" / "summary.json");
  nlohmann::json executed;
  for (const auto& call : s["planner_calls"]) {
    if (call["executed"].get<bool>() && executed.is_null()) executed = call;
  }
  ASSERT_FALSE(executed.is_null()) << s["planner_calls"];
  EXPECT_EQ(executed["planner"], "route");
  EXPECT_EQ(executed["robots"], nlohmann::json::array({0}));
  EXPECT_EQ(executed["status"], "route");
  const auto check = run_certnav({"check", "--skip-proof", (dir / "run").string(), "--rerun"});
  EXPECT_TRUE(test::holds_but_the_proof(check)) << check.output;
}

// Two robots, each driven by the field into its own wall, 20 m apart: their route escapes cannot
// interact, so they run at once as one certified joint path ("concurrent"), each robot's own route plan
// certified beside it; one at a time (executive.concurrent_escapes = 1) they take two escapes, in turn.
nlohmann::json two_walls(double concurrent_escapes) {
  const auto wall = [](double x) {
    return nlohmann::json{{"outer", {{x - 0.5, 0.0}, {x + 0.5, 0.0}, {x + 0.5, 8.0}, {x - 0.5, 8.0}}},
                          {"holes", nlohmann::json::array()}};
  };
  return {{"format", "certnav-scene/1"},
          {"name", "two-walls"},
          {"workspace", {{"min", {0.0, 0.0}}, {"max", {40.0, 10.0}}}},
          {"obstacles", {{"circles", nlohmann::json::array()}, {"polygons", {wall(10.0), wall(30.0)}}}},
          {"robots",
           {{{"radius_m", 0.2}, {"start", {7.0, 2.0}}, {"goal", {13.0, 2.0}}},
            {{"radius_m", 0.2}, {"start", {27.0, 2.5}}, {"goal", {33.0, 2.5}}}}},
          {"parameters", {{"executive", {{"concurrent_escapes", concurrent_escapes}}}}}};
}

TEST(EscapePlannerChoice, EscapesFarApartRunAtOnceAsOneCertifiedJointPath) {
  TempDir dir;
  nlohmann::json summaries[2];
  for (int k = 0; k < 2; ++k) {
    const std::string name = k == 0 ? "together" : "in-turn";
    const auto file = dir.write(name + ".json", two_walls(k == 0 ? 32.0 : 1.0).dump());
    const auto out = dir / name;
    const auto run = run_certnav({"-q", "simulate", file.string(), "--method", "hybrid", "--out", out.string()});
    ASSERT_EQ(run.exit_code, 0) << run.output;
    summaries[k] = read_json(out / "summary.json");
    const auto check = run_certnav({"check", "--skip-proof", out.string(), "--rerun"});
    EXPECT_TRUE(test::holds_but_the_proof(check)) << check.output;
  }
  const nlohmann::json& together = summaries[0];
  EXPECT_EQ(together["escapes"], 1);
  int parts = 0;
  nlohmann::json executed;
  for (const auto& call : together["planner_calls"]) {
    if (call["executed"].get<bool>()) executed = call;
    if (call["status"] == "certified; runs in the concurrent escape") ++parts;
  }
  ASSERT_FALSE(executed.is_null());
  EXPECT_EQ(executed["planner"], "concurrent");
  EXPECT_EQ(executed["robots"].size(), 2U);
  EXPECT_EQ(parts, 2);
  const nlohmann::json& in_turn = summaries[1];
  EXPECT_EQ(in_turn["escapes"], 2);
  for (const auto& call : in_turn["planner_calls"]) EXPECT_NE(call["planner"], "concurrent");
  EXPECT_LT(together["sim_time_s"].get<double>(), in_turn["sim_time_s"].get<double>());
}

// The executed call of a run's summary, and the calls that run in it as parts of a concurrent escape.
std::pair<nlohmann::json, std::vector<nlohmann::json>> executed_and_parts(const nlohmann::json& s) {
  nlohmann::json executed;
  std::vector<nlohmann::json> parts;
  for (const auto& call : s["planner_calls"]) {
    if (call["executed"].get<bool>() && executed.is_null()) executed = call;
    if (call["status"].get<std::string>().ends_with("; runs in the concurrent escape")) parts.push_back(call);
  }
  return {executed, parts};
}

// Three robots swapping sides through one door: each one's route escape alone is certified, but at once
// they would meet in the door. Each goes when the one before it has reached a waypoint past the door, in
// one joint escape certified as a whole (and proven by check); one escape at a time, they take three, a
// deadlock after each, and arrive later.
TEST(EscapePlannerChoice, RobotsThroughOneDoorGoInOneJointEscapeEachStartingWhenTheOneBeforeHasPassed) {
  TempDir dir;
  nlohmann::json scene = read_json(kTight + "door-swap-3.json");
  nlohmann::json summaries[2];
  for (int k = 0; k < 2; ++k) {
    if (k == 1) scene["parameters"]["executive"]["concurrent_escapes"] = 1;
    const auto file = dir.write(k == 0 ? "together.json" : "in-turn.json", scene.dump());
    const auto out = dir / (k == 0 ? "together" : "in-turn");
    const auto run = run_certnav({"-q", "simulate", file.string(), "--method", "hybrid", "--out", out.string()});
    ASSERT_EQ(run.exit_code, 0) << run.output;
    summaries[k] = read_json(out / "summary.json");
    EXPECT_EQ(summaries[k]["status"], "success");
  }
  const auto check = run_certnav({"check", (dir / "together").string()});
  EXPECT_EQ(check.exit_code, 0) << check.output;
  const auto [executed, parts] = executed_and_parts(summaries[0]);
  EXPECT_EQ(summaries[0]["escapes"], 1);
  ASSERT_FALSE(executed.is_null());
  EXPECT_EQ(executed["planner"], "concurrent");
  EXPECT_EQ(executed["robots"].size(), 3U);
  EXPECT_EQ(parts.size(), 3U);
  // In the joint path a robot holds its start while the one before it goes (a later start).
  const nlohmann::json joint = read_json(dir / "together" / executed["certificate"].get<std::string>());
  const auto& path = joint["path"];
  ASSERT_GE(path.size(), 2U);
  bool holds_its_start = false;
  for (std::size_t m = 0; m < path[0].size(); ++m) holds_its_start = holds_its_start || path[1][m] == path[0][m];
  EXPECT_TRUE(holds_its_start);
  EXPECT_EQ(summaries[1]["escapes"], 3);
  EXPECT_LT(summaries[0]["makespan_s"].get<double>(), summaries[1]["makespan_s"].get<double>());
}

// In the field of posts (seed 11) two robots' escapes keep apart from the first only starting later, and
// so would lengthen it while four stuck robots outside it hold station: they are left out, the escape runs
// as long as the parts that go at once, and the field carries the rest on.
TEST(EscapePlannerChoice, ALaterStartThatWouldHoldUpTheRobotsOutsideTheEscapeIsLeftOut) {
  TempDir dir;
  const auto out = dir / "run";
  const nlohmann::json s = successful_hybrid_run(out, "posts-8.json", {"--seed", "11"});
  ASSERT_FALSE(s.is_null());
  std::size_t held_back = 0;
  for (const auto& call : s["planner_calls"]) {
    held_back += call["status"].get<std::string>().find("would hold up the robots outside it") != std::string::npos;
  }
  EXPECT_GE(held_back, 1U);
  const auto check = run_certnav({"check", "--skip-proof", out.string(), "--rerun"});
  EXPECT_TRUE(test::holds_but_the_proof(check)) << check.output;
}

// Ten robots round a pillar going to the antipodal points: after the first joint escape's robots have
// joined, the routes of robots 5, 6 and 1 pass where some of them stand, so no start keeps their own route
// plans apart from theirs. Planned again with every joined robot where it ends, each joins, starting once they
// are out of its way; each passes where they stood, so no certificate of its own vouches for it (none is
// issued: every certificate is tied to the robots where they stand at the call), and only the joint path is
// certified, which check re-verifies with the closed-loop proof. One escape for all ten (47 s); without them the
// three waited for two more escapes (88.6 s).
TEST(EscapePlannerChoice, ARobotWhoseWayPassesWhereTheJoinedStandGoesOnceTheyHaveGoneCertifiedOnlyInTheJointPath) {
  TempDir dir;
  const auto out = dir / "run";
  const nlohmann::json s = successful_hybrid_run(out, "pillar-10.json");
  ASSERT_FALSE(s.is_null());
  std::size_t joint_only = 0;
  for (const auto& call : s["planner_calls"]) {
    if (call["status"] != "planned; runs in the concurrent escape") continue;
    ++joint_only;
    EXPECT_TRUE(call["certificate"].is_null()) << call;
    EXPECT_FALSE(call["executed"].get<bool>()) << call;
    // the executed joint call of the same deadlock holds its robot
    bool in_a_joint_escape = false;
    for (const auto& joint : s["planner_calls"]) {
      if (joint["t"] != call["t"] || !joint["executed"].get<bool>()) continue;
      EXPECT_EQ(joint["planner"], "concurrent");
      for (const auto& robot : joint["robots"]) in_a_joint_escape = in_a_joint_escape || robot == call["robots"][0];
    }
    EXPECT_TRUE(in_a_joint_escape) << call;
  }
  EXPECT_GE(joint_only, 1U);
  EXPECT_LT(s["makespan_s"].get<double>(), 80.0);
  const auto check = run_certnav({"check", out.string()});
  EXPECT_EQ(check.exit_code, 0) << check.output;
}

// In the T-junction with six robots, robot 1's way passes robot 5, which is itself in the first escape (it
// makes way for robot 2), and then robot 4: planned with robot 5 where it comes back, robot 4 makes way for
// robot 1 in the same joint escape, once the first make-way has passed. One escape instead of two (88.7 s).
TEST(EscapePlannerChoice, AMakeWayPlanPlannedWithTheJoinedRobotsWhereTheyEndRunsInTheFirstEscape) {
  TempDir dir;
  const auto out = dir / "run";
  const nlohmann::json s = successful_hybrid_run(out, "t-junction-6.json");
  ASSERT_FALSE(s.is_null());
  EXPECT_EQ(s["escapes"], 1);
  const auto [executed, parts] = executed_and_parts(s);
  ASSERT_EQ(parts.size(), 2U);
  EXPECT_EQ(parts[0]["status"], "certified; runs in the concurrent escape");
  EXPECT_EQ(parts[1]["status"], "planned; runs in the concurrent escape");
  EXPECT_EQ(parts[1]["planner"], "make-way");
  EXPECT_TRUE(parts[1]["certificate"].is_null());
  EXPECT_EQ(executed["robots"].size(), 4U);
  EXPECT_LT(s["makespan_s"].get<double>(), 80.0);
  const auto check = run_certnav({"check", "--skip-proof", out.string(), "--rerun"});
  EXPECT_TRUE(test::holds_but_the_proof(check)) << check.output;
}

// In the S-shaped corridor, after the first two have gone, two robots are held up by one arrived robot
// each, at the two ends of the corridor: their make-way plans run together.
TEST(EscapePlannerChoice, MakeWayPlansFarApartRunTogether) {
  TempDir dir;
  const auto out = dir / "run";
  const nlohmann::json s = successful_hybrid_run(out, "zigzag-4.json");
  ASSERT_FALSE(s.is_null());
  std::size_t make_way_parts = 0;
  for (const auto& part : executed_and_parts(s).second) make_way_parts += part["planner"] == "make-way" ? 1U : 0U;
  EXPECT_EQ(make_way_parts, 2U);
  const auto check = run_certnav({"check", "--skip-proof", out.string(), "--rerun"});
  EXPECT_TRUE(test::holds_but_the_proof(check)) << check.output;
}

TEST(EscapePlannerChoice, ThePapersEstWritesWhatItWroteBeforeTheChoiceAndRerunsToTheSameBytes) {
  TempDir dir;
  const auto run = run_certnav({"-q", "simulate", kTight + "door-swap-3.json", "--method", "hybrid", "--planner", "est",
                                "--out", (dir / "run").string()});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json s = read_json(dir / "run" / "summary.json");
  EXPECT_EQ(s["planner"], "est");
  EXPECT_EQ(read_json(dir / "run" / "manifest.json")["invocation"]["planner"], "");
  for (const auto& call : s["planner_calls"]) EXPECT_FALSE(call.contains("planner")) << call;
  const auto check = run_certnav({"check", "--skip-proof", (dir / "run").string(), "--rerun"});
  EXPECT_TRUE(test::holds_but_the_proof(check)) << check.output;
}

TEST(EscapePlannerChoice, ThePortfolioIsTheHybridsOnly) {
  TempDir dir;
  const auto run = run_certnav({"simulate", kTight + "door-swap-3.json", "--method", "centralized", "--planner",
                                "portfolio", "--out", (dir / "run").string()});
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("portfolio is the hybrid's"), std::string::npos) << run.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "run" / "summary.json"));
  const auto unknown =
      run_certnav({"simulate", kTight + "door-swap-3.json", "--planner", "prm", "--out", (dir / "run2").string()});
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
}

}  // namespace
}  // namespace certnav
