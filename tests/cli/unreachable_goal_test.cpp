// A goal the robot's disc cannot reach is bad input (exit 2) at `scene check` and at the start of
// `simulate`, naming the robot and where the map blocks it; nothing is written. Solvable scenes pass.
#include "test_utilities/run_certnav.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace certnav {
namespace {

using test::run_certnav;
using test::TempDir;

// Two rooms of [0, 10] x [0, 6] split by the wall x in [4.9, 5.1], with a door y in [3 − w/2, 3 + w/2].
std::string two_rooms(const std::string& door_low, const std::string& door_high) {
  return R"({"workspace": {"min": [0, 0], "max": [10, 6]},
  "obstacles": {"polygons": [{"outer": [[4.9, -1], [5.1, -1], [5.1, )" +
         door_low + R"(], [4.9, )" + door_low + R"(]]},
                             {"outer": [[4.9, )" +
         door_high + R"(], [5.1, )" + door_high + R"(], [5.1, 7], [4.9, 7]]}]},
  "robots": [{"radius_m": 0.3, "start": [2, 3], "goal": [8, 3], "label": "to the east room"}]})";
}

void expect_contains(const std::string& text, const std::string& needle) {
  EXPECT_NE(text.find(needle), std::string::npos) << "missing '" << needle << "' in: " << text;
}

void expect_refusal_names_the_door(const test::RunResult& result) {
  EXPECT_EQ(result.exit_code, 2) << result.output;
  expect_contains(result.output, "robots[0].goal");
  expect_contains(result.output, "robot 0 (\"to the east room\")");
  expect_contains(result.output, "radius 0.3 m");
  // The 0.4 m door at x in [4.9, 5.1], y = 3.
  const auto at = result.output.find("narrows to ");
  ASSERT_NE(at, std::string::npos) << result.output;
  double width = 0.0, x = 0.0, y = 0.0;
  ASSERT_EQ(std::sscanf(result.output.c_str() + at, "narrows to %lf m at (%lf, %lf)", &width, &x, &y), 3)
      << result.output;
  EXPECT_NEAR(width, 0.4, 0.01) << result.output;
  EXPECT_NEAR(x, 5.0, 0.11) << result.output;
  EXPECT_NEAR(y, 3.0, 0.02) << result.output;
  expect_contains(result.output, "needs 2r = 0.6 m");
  EXPECT_EQ(result.output.find("internal error"), std::string::npos) << result.output;
}

TEST(UnreachableGoal, SceneCheckRefusesADoorNarrowerThanTheRobotAndWritesNothing) {
  TempDir dir;
  const auto scene = dir.write("s.json", two_rooms("2.8", "3.2"));
  expect_refusal_names_the_door(run_certnav({"scene", "check", scene.string(), "--out", (dir / "out").string()}));
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "scene.resolved.json"));
}

TEST(UnreachableGoal, SimulateRefusesItBeforeAnyPlanningAndWritesNothing) {
  TempDir dir;
  const auto scene = dir.write("s.json", two_rooms("2.8", "3.2"));
  const auto out = dir / "run";
  expect_refusal_names_the_door(run_certnav({"simulate", scene.string(), "--out", out.string()}));
  EXPECT_TRUE(!std::filesystem::exists(out) || std::filesystem::is_empty(out)) << "something was written";
}

TEST(UnreachableGoal, ADoorJustWiderThanTheRobotIsAccepted) {
  TempDir dir;
  const auto scene = dir.write("s.json", two_rooms("2.699", "3.301"));  // 0.602 m for 2r = 0.6 m
  const auto result = run_certnav({"scene", "check", scene.string()});
  EXPECT_EQ(result.exit_code, 0) << result.output;
}

TEST(UnreachableGoal, EveryBundledSceneIsAccepted) {
  for (const char* name :
       {"scene1.json", "willow-garage.json", "mit-building31.json", "mit-stata-basement.json", "ut-gdc-3ne.json"}) {
    const auto result = run_certnav({"--quiet", "scene", "check", std::string(CERTNAV_SCENES_DIR) + "/" + name});
    EXPECT_EQ(result.exit_code, 0) << name << ": " << result.output;
  }
}

}  // namespace
}  // namespace certnav
