// The ranges of a ROS map's resolution and origin (world_limits.hpp): refused outside them as the map is
// read, naming the YAML file and the field; accepted, and imported, at their edges.
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/map_obstacles.hpp"
#include "certnav/lib/occupancy_map.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/lib/world.hpp"
#include "certnav/lib/world_limits.hpp"
#include "test_utilities/temp_dir.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <string>

namespace certnav {
namespace {

using test::pgm_from_rows;
using test::TempDir;

constexpr double kMax = WorldLimits::kMaxCoordinate_m;

// A 10 x 8 room (walls one cell thick) with the given header values, written exactly as given.
std::string room(const TempDir& dir, const std::string& resolution, const std::string& origin) {
  std::vector<std::string> rows(8, "#........#");
  rows.front() = rows.back() = std::string(10, '#');
  dir.write("m.pgm", pgm_from_rows(rows));
  return dir
      .write("m.yaml", "image: m.pgm\nresolution: " + resolution + "\norigin: " + origin +
                           "\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
      .string();
}

// The message of the InputError `load` throws, or "accepted".
template <typename Load>
std::string refusal(Load load) {
  try {
    load();
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

void expect_refused(const std::string& what, const std::string& field, const std::string& got) {
  EXPECT_NE(what.find("m.yaml: " + field + ": expected "), std::string::npos) << what;
  EXPECT_NE(what.find("got " + got), std::string::npos) << what;
}

TEST(MapRanges, RefusesAResolutionBelowTheFinestCell) {
  TempDir dir;
  expect_refused(refusal([&] { load_ros_map(room(dir, "1e-9", "[0, 0, 0]")); }), "resolution", "1e-09");
  expect_refused(refusal([&] { load_ros_map(room(dir, "9.99e-7", "[0, 0, 0]")); }), "resolution", "9.99e-07");
  EXPECT_EQ(refusal([&] { load_ros_map(room(dir, "1e-6", "[0, 0, 0]")); }), "accepted");
}

TEST(MapRanges, RefusesAnOriginWhoseGridLinesLeaveTheWorldsRange) {
  TempDir dir;
  expect_refused(refusal([&] { load_ros_map(room(dir, "0.05", "[1e308, 0, 0]")); }), "origin[0]", "1e+308");
  expect_refused(refusal([&] { load_ros_map(room(dir, "0.05", "[0, -1e308, 0]")); }), "origin[1]", "-1e+308");
  // The far edge counts: 10 cells of 0.5 m from 1e6 − 4 m end 1 m beyond the range.
  expect_refused(refusal([&] { load_ros_map(room(dir, "0.5", "[999996, 0, 0]")); }), "origin[0]", "999996");
  EXPECT_EQ(refusal([&] { load_ros_map(room(dir, "0.5", "[999995, -1e6, 0]")); }), "accepted");
}

TEST(MapRanges, RefusesAResolutionWhoseExtentAloneLeavesTheRange) {
  TempDir dir;
  // 10 cells of 1e5 m reach 1e6 m from any origin; one more metre a cell does not fit.
  EXPECT_EQ(refusal([&] { load_ros_map(room(dir, "100000", "[0, 0, 0]")); }), "accepted");
  expect_refused(refusal([&] { load_ros_map(room(dir, "100001", "[0, 0, 0]")); }), "resolution", "100001");
}

TEST(MapRanges, RefusesACellOutsideTheCoversRangeOfEpsilon) {
  TempDir dir;
  Scene scene = scene_from_ros_map(room(dir, "1e-6", "[0, 0, 0]"));
  // ε = 0.05 m is 5·10⁴ such cells: the cover's work per pixel would be unbounded.
  const std::string what = refusal([&] { (void)build_world(scene); });
  expect_refused(what, "resolution", "1e-06");
  EXPECT_NE(what.find("epsilon = 0.05 m"), std::string::npos) << what;
  scene.parameters.approx.epsilon_m = WorldLimits::kMaxEpsilonPerCell * 1e-6;
  EXPECT_EQ(refusal([&] { (void)build_world(scene); }), "accepted");
  scene = scene_from_ros_map(room(dir, "3.2", "[0, 0, 0]"));  // 64 ε for the default ε
  EXPECT_EQ(refusal([&] { (void)build_world(scene); }), "accepted");
  scene = scene_from_ros_map(room(dir, "3.3", "[0, 0, 0]"));
  expect_refused(refusal([&] { (void)build_world(scene); }), "resolution", "3.3");
}

TEST(MapRanges, APointFarOffAFineMapIsOutsideItsWindowNotAnOverflow) {
  // 10⁶ m off a map of 1e-6 m cells is 10¹² cells: past int, so clamped before the conversion.
  TempDir dir;
  const OccupancyMap map = load_ros_map(room(dir, "1e-6", fmt::format("[{}, {}, 0]", -kMax, -kMax)));
  const std::string far = refusal([&] {
    extract_map_obstacles(map, std::nullopt, {{{kMax, kMax}, "seed"}}, "s.json");
  });
  EXPECT_NE(far.find("s.json: seed: expected a point inside the map's crop window"), std::string::npos) << far;
  const std::string crop = refusal([&] {
    extract_map_obstacles(map, Box{{kMax - 1.0, kMax - 1.0}, {kMax, kMax}}, {}, "s.json");
  });
  EXPECT_NE(crop.find("s.json: map.crop: expected a window overlapping the map"), std::string::npos) << crop;
  const std::string before = refusal([&] {
    extract_map_obstacles(map, Box{{-kMax, -kMax}, {-kMax + 1e-7, -kMax + 1e-7}}, {}, "s.json");
  });
  EXPECT_NE(before.find("s.json: map.crop: expected a window overlapping the map"), std::string::npos) << before;
}

}  // namespace
}  // namespace certnav
