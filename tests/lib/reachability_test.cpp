// Goals the robot's disc cannot reach: refused with a witness, and never a solvable instance refused.
#include "certnav/lib/reachability.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/lib/scene_sampler.hpp"
#include "certnav/lib/world.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

namespace certnav {
namespace {

using test::map_yaml;
using test::pgm_from_rows;
using test::TempDir;

constexpr double kRadius = 0.3;

// A ring rotated by `angle` about `pivot` (as a JSON list of [x, y]).
std::string ring_json(const std::vector<Vec2>& ring, double angle, const Vec2& pivot) {
  std::ostringstream out;
  out.precision(17);
  out << "[";
  for (std::size_t k = 0; k < ring.size(); ++k) {
    const Vec2 d = ring[k] - pivot;
    const Vec2 q = pivot + Vec2(std::cos(angle) * d.x() - std::sin(angle) * d.y(),
                                std::sin(angle) * d.x() + std::cos(angle) * d.y());
    out << (k > 0 ? ", " : "") << "[" << q.x() << ", " << q.y() << "]";
  }
  out << "]";
  return out.str();
}

// Two rooms of [0, 10] x [0, 10] split by a 0.2 m wall through (5, 5) turned by `angle`, with a door of
// `door_m` centred on (5, 5); the robot goes from the left room to the right one.
std::string two_rooms(double door_m, double angle = 0.0) {
  const Vec2 pivot(5.0, 5.0);
  const double h = door_m / 2.0;
  const std::string lower = ring_json({{4.9, -3.0}, {5.1, -3.0}, {5.1, 5.0 - h}, {4.9, 5.0 - h}}, angle, pivot);
  const std::string upper = ring_json({{4.9, 5.0 + h}, {5.1, 5.0 + h}, {5.1, 13.0}, {4.9, 13.0}}, angle, pivot);
  std::ostringstream out;
  out << R"({"workspace": {"min": [0, 0], "max": [10, 10]},
  "obstacles": {"polygons": [{"outer": )"
      << lower << R"(}, {"outer": )" << upper << R"(}]},
  "robots": [{"radius_m": 0.2, "start": [1, 8], "goal": [1, 2]},
             {"radius_m": )"
      << kRadius << R"(, "start": [2, 5], "goal": [8, 5], "label": "door crosser"}]})";
  return out.str();
}

World world_of(const TempDir& dir, const std::string& text) {
  return build_world(load_scene(dir.write("s.json", text).string()));
}

std::string refusal(const TempDir& dir, const std::string& text) {
  try {
    world_of(dir, text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

void expect_contains(const std::string& text, const std::string& needle) {
  EXPECT_NE(text.find(needle), std::string::npos) << "missing '" << needle << "' in: " << text;
}

TEST(Reachability, ADoorNarrowerThanTheDiscIsRefusedNamingTheRobotAndTheDoor) {
  TempDir dir;
  const std::string what = refusal(dir, two_rooms(0.5));  // 2r = 0.6 m
  expect_contains(what, "robots[1].goal");
  expect_contains(what, "robot 1 (\"door crosser\")");
  expect_contains(what, "radius 0.3 m");
  expect_contains(what, "needs 2r = 0.6 m");
  // The narrowest passage is the door, at (5, 5), about 0.5 m wide.
  const auto at = what.find("narrows to ");
  ASSERT_NE(at, std::string::npos) << what;
  double width = 0.0, x = 0.0, y = 0.0;
  ASSERT_EQ(std::sscanf(what.c_str() + at, "narrows to %lf m at (%lf, %lf)", &width, &x, &y), 3) << what;
  EXPECT_NEAR(width, 0.5, 0.06) << what;
  EXPECT_NEAR(x, 5.0, 0.15) << what;
  EXPECT_NEAR(y, 5.0, 0.15) << what;
}

TEST(Reachability, ADoorJustWideEnoughIsAcceptedAtAnyResolution) {
  // The over-approximation covers every valid centre, so a door 2 mm wider than the disc passes however
  // coarse the grid: the must-not-refuse direction.
  TempDir dir;
  EXPECT_EQ(refusal(dir, two_rooms(2 * kRadius + 0.002)), "accepted");
  const World world = world_of(dir, two_rooms(2 * kRadius + 0.002));
  for (const double cell : {0.01, 0.0375, 0.1, 0.7}) {
    ReachabilityGrid grid(world.geometry, world.workspace, kRadius, cell);
    EXPECT_TRUE(grid.may_connect({2, 5}, {8, 5})) << "cell " << cell;
  }
}

TEST(Reachability, ACoarserGridOnlyRefusesLess) {
  TempDir dir;
  const World world = world_of(dir, two_rooms(2 * kRadius + 0.002));
  ReachabilityGrid fine(world.geometry, world.workspace, kRadius,
                        ReachabilityGrid::reachability_cell_m(world.workspace, kRadius));
  EXPECT_TRUE(fine.may_connect({2, 5}, {8, 5}));
  // A disc 0.1 m wider is refused by the default grid and let through by a grid too coarse to see it.
  ReachabilityGrid refused(world.geometry, world.workspace, kRadius + 0.05,
                           ReachabilityGrid::reachability_cell_m(world.workspace, kRadius + 0.05));
  EXPECT_FALSE(refused.may_connect({2, 5}, {8, 5}));
  ReachabilityGrid coarse(world.geometry, world.workspace, kRadius + 0.05, 1.0);
  EXPECT_TRUE(coarse.may_connect({2, 5}, {8, 5}));
}

TEST(Reachability, AnOddAngleDoorIsJudgedLikeAStraightOne) {
  TempDir dir;
  const double angle = 0.5236 + 0.1;  // about 36°
  EXPECT_EQ(refusal(dir, two_rooms(2 * kRadius + 0.002, angle)), "accepted");
  const std::string what = refusal(dir, two_rooms(0.45, angle));
  expect_contains(what, "robots[1].goal");
  expect_contains(what, "needs 2r = 0.6 m");
}

TEST(Reachability, AGoalInAnEnclosedPocketIsRefused) {
  TempDir dir;
  const std::string text = R"({"workspace": {"min": [0, 0], "max": [10, 10]},
  "obstacles": {"polygons": [{"outer": [[6, 6], [9, 6], [9, 9], [6, 9]], "holes": [[[6.5, 6.5], [6.5, 8.5], [8.5, 8.5], [8.5, 6.5]]]}]},
  "robots": [{"radius_m": 0.2, "start": [1, 1], "goal": [7.5, 7.5]}]})";
  const std::string what = refusal(dir, text);
  expect_contains(what, "robots[0].goal");
  expect_contains(what, "enclosed");
}

TEST(Reachability, AMapWithACorridorNarrowerThanTheDiscIsRefused) {
  // Two rooms joined by a corridor 3 cells (0.3 m) wide: open to a 0.1 m robot, closed to a 0.2 m one.
  TempDir dir;
  std::vector<std::string> rows(20, std::string(30, '#'));
  for (int r = 2; r < 18; ++r) {
    for (int c = 2; c < 12; ++c) rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = '.';
    for (int c = 18; c < 28; ++c) rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = '.';
  }
  for (int c = 12; c < 18; ++c) {
    for (int r = 9; r < 12; ++r) rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = '.';
  }
  dir.write("m.pgm", pgm_from_rows(rows));
  dir.write("m.yaml", map_yaml("m.pgm", 0.1));
  const auto scene = [](const std::string& radius) {
    return R"({"map": {"yaml": "m.yaml"}, "robots": [{"radius_m": )" + radius +
           R"(, "start": [0.6, 1.0], "goal": [2.4, 1.0]}]})";
  };
  EXPECT_EQ(refusal(dir, scene("0.1")), "accepted");
  const std::string what = refusal(dir, scene("0.2"));
  expect_contains(what, "robots[0].goal");
  expect_contains(what, "needs 2r = 0.4 m");
  double width = 0.0, x = 0.0, y = 0.0;
  const auto at = what.find("narrows to ");
  ASSERT_NE(at, std::string::npos) << what;
  ASSERT_EQ(std::sscanf(what.c_str() + at, "narrows to %lf m at (%lf, %lf)", &width, &x, &y), 3) << what;
  EXPECT_NEAR(width, 0.3, 0.03) << what;
  EXPECT_GT(x, 1.15) << what;  // in the corridor, x in [1.2, 1.8], y in [0.8, 1.1]
  EXPECT_LT(x, 1.85) << what;
  EXPECT_NEAR(y, 0.95, 0.1) << what;
}

// Sampled robots are drawn again when no path of their disc joins start and goal: with a door too
// narrow for them, every sampled robot stays in its own room (uniform draws would cross it half the time).
TEST(Reachability, SampledRobotsNeverGetAnUnreachableGoal) {
  TempDir dir;
  nlohmann::json text = nlohmann::json::parse(two_rooms(0.1));
  text["robots"] = nlohmann::json::array();
  Scene scene = load_scene(dir.write("empty.json", text.dump()).string());
  const World world = build_world(scene);
  SampleOptions options;
  options.robots = 12;
  options.radius_m = kRadius;
  options.wall_margin_m = 0.05;
  options.min_travel_m = 3.0;
  sample_robots(scene, world, options);
  ASSERT_EQ(scene.robots.size(), 12U);
  for (const RobotSpec& r : scene.robots)
    EXPECT_EQ(r.start.x() < 5.0, r.goal.x() < 5.0) << r.start.transpose() << " -> " << r.goal.transpose();
  EXPECT_NO_THROW(check_goals_reachable(scene, world));
}

}  // namespace
}  // namespace certnav
