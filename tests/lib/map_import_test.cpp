// Import of ROS maps: classification, the free-region rule and exact polygonization.
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/map_obstacles.hpp"
#include "certnav/lib/obstacle_geometry.hpp"
#include "certnav/lib/occupancy_map.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace certnav {
namespace {

using test::map_yaml;
using test::pgm_from_rows;
using test::TempDir;

OccupancyMap load(const TempDir& dir, const std::vector<std::string>& rows, double resolution = 1.0) {
  dir.write("m.pgm", pgm_from_rows(rows));
  return load_ros_map(dir.write("m.yaml", map_yaml("m.pgm", resolution)).string());
}

TEST(OccupancyMap, AnImageNameTheFileSystemRefusesIsAnInputErrorNamingTheImageField) {
  // Fuzzing found a 300-byte image name: std::filesystem threw "File name too long" past the importer.
  TempDir dir;
  const auto yaml = dir.write("m.yaml", map_yaml(std::string(300, 'x') + ".pgm", 1.0));
  try {
    load_ros_map(yaml.string());
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("image"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("File name too long"), std::string::npos) << e.what();
  }
}

TEST(OccupancyMap, AModeOrImageThatIsNotAScalarIsAnInputErrorNamingIt) {
  // Fuzzing found "mode:" holding a mapping: yaml-cpp's bad conversion escaped the importer.
  TempDir dir;
  dir.write("m.pgm", pgm_from_rows({"..", ".."}));
  for (const auto& [text, field] : std::vector<std::pair<std::string, std::string>>{
           {map_yaml("m.pgm", 1.0) + "mode: {a: 1}\n", "mode"}, {"image: [1, 2]\nresolution: 1\norigin: [0, 0, 0]\n", "image"}}) {
    const auto yaml = dir.write("m.yaml", text);
    try {
      load_ros_map(yaml.string());
      ADD_FAILURE() << "accepted " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

TEST(OccupancyMap, ClassifiesAsMapServerAndPutsRowZeroAtTheBottom) {
  TempDir dir;
  const OccupancyMap map = load(dir, {"#.?", "..."});
  ASSERT_EQ(map.width, 3);
  ASSERT_EQ(map.height, 2);
  EXPECT_EQ(map.at(0, 1), CellState::kOccupied);  // top-left of the image is row 1 (top)
  EXPECT_EQ(map.at(1, 1), CellState::kFree);
  EXPECT_EQ(map.at(2, 1), CellState::kUnknown);
  EXPECT_EQ(map.at(0, 0), CellState::kFree);
}

// A 4 x 4 free room with one occupied cell in the middle of a 6 x 6 window (whose border is wall):
// the room's boundary is one square hole of the frame, the occupied cell an island of 4 unit edges.
TEST(MapObstacles, TinyPgmImportsToTheExpectedPolygons) {
  TempDir dir;
  const OccupancyMap map = load(dir, {"######",
                                      "#....#",
                                      "#.#..#",
                                      "#....#",
                                      "#....#",
                                      "######"});
  const MapObstacles obstacles = extract_map_obstacles(map, std::nullopt, {{{1.5, 1.5}, "seed"}}, "test");
  EXPECT_EQ(obstacles.stats.free_region_cells, 15);
  EXPECT_EQ(obstacles.stats.boundary_loops, 2);
  EXPECT_EQ(obstacles.stats.boundary_unit_edges, 16 + 4);
  ASSERT_EQ(obstacles.polygons.size(), 2U);  // the frame (with one hole) and the island
  const Polygon& frame = obstacles.polygons[0];
  ASSERT_EQ(frame.holes.size(), 1U);
  // The room is [1, 5] x [1, 5]: four corners, collinear unit edges merged.
  Ring hole = frame.holes[0];
  ASSERT_EQ(hole.size(), 4U);
  std::sort(hole.begin(), hole.end(), [](const Vec2& a, const Vec2& b) { return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y(); });
  EXPECT_EQ(hole[0], Vec2(1, 1));
  EXPECT_EQ(hole[1], Vec2(1, 5));
  EXPECT_EQ(hole[2], Vec2(5, 1));
  EXPECT_EQ(hole[3], Vec2(5, 5));
  // The island is the cell [2, 3] x [3, 4] (image row 2 from the top is row 3 from the bottom).
  const Ring& island = obstacles.polygons[1].outer;
  ASSERT_EQ(island.size(), 4U);
  for (const Vec2& v : island) {
    EXPECT_TRUE((v.x() == 2 || v.x() == 3) && (v.y() == 3 || v.y() == 4)) << v.transpose();
  }
  // Every segment keeps the obstacle on its left: the island's ring runs counter-clockwise.
  double twice_area = 0.0;
  for (std::size_t k = 0; k < island.size(); ++k) {
    const Vec2& p = island[k];
    const Vec2& q = island[(k + 1) % island.size()];
    twice_area += p.x() * q.y() - q.x() * p.y();
  }
  EXPECT_GT(twice_area, 0.0);
}

TEST(MapObstacles, FreeRegionRuleDropsAnIsolatedFreeSpeckAndKeepsAnOccupiedOne) {
  TempDir dir;
  // A free speck at image (5, 1) enclosed by walls; an occupied speck at (2, 3) inside the room.
  const OccupancyMap map = load(dir, {"########",
                                      "#....#.#",
                                      "#....###",
                                      "#.#....#",
                                      "#......#",
                                      "########"});
  const MapObstacles obstacles = extract_map_obstacles(map, std::nullopt, {{{1.5, 1.5}, "seed"}}, "test");
  EXPECT_EQ(obstacles.stats.free_cells_dropped, 1);
  const ObstacleGeometry geometry({}, {}, obstacles);
  EXPECT_TRUE(geometry.contains({6.5, 4.5}));   // the dropped free speck is now obstacle
  EXPECT_TRUE(geometry.contains({2.5, 2.5}));   // the occupied speck stays an obstacle
  EXPECT_FALSE(geometry.contains({3.5, 2.5}));  // free space next to it
  // Its exact clearance: the speck is the unit square [2, 3] x [2, 3].
  const DistanceBound d = geometry.distance({4.0, 2.5});
  EXPECT_LE(d.lower_m, 1.0);
  EXPECT_GE(d.upper_m, 1.0);
}

TEST(MapObstacles, DiagonalTouchKeepsObstaclesEightConnected) {
  TempDir dir;
  // Two occupied cells touching at a corner inside a room form ONE island loop.
  const OccupancyMap map = load(dir, {"######",
                                      "#....#",
                                      "#.#..#",
                                      "#..#.#",
                                      "#....#",
                                      "######"});
  const MapObstacles obstacles = extract_map_obstacles(map, std::nullopt, {{{1.5, 1.5}, "seed"}}, "test");
  EXPECT_EQ(obstacles.stats.boundary_loops, 2);  // the room and one island
  EXPECT_EQ(obstacles.stats.boundary_unit_edges, 16 + 8);
}

TEST(MapObstacles, UnknownCellsAreObstacle) {
  TempDir dir;
  const OccupancyMap map = load(dir, {"#####", "#.?.#", "#...#", "#####"});
  const MapObstacles obstacles = extract_map_obstacles(map, std::nullopt, {{{1.5, 1.5}, "seed"}}, "test");
  const ObstacleGeometry geometry({}, {}, obstacles);
  EXPECT_TRUE(geometry.contains({2.5, 2.5}));
}

TEST(MapObstacles, SeedInAWallIsAnInputErrorNamingTheField) {
  TempDir dir;
  const OccupancyMap map = load(dir, {"#####", "#...#", "#####"});
  try {
    extract_map_obstacles(map, std::nullopt, {{{0.5, 0.5}, "robots[0].start"}}, "scene.json");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "robots[0].start");
    EXPECT_EQ(e.file(), "scene.json");
  }
}

TEST(MapObstacles, CropWindowBoundsTheFreeSpace) {
  TempDir dir;
  // An open map: all free. Cropped to [1, 4] x [1, 3], the window's border cells become walls.
  const OccupancyMap map = load(dir, {"......", "......", "......", "......"});
  const MapObstacles obstacles = extract_map_obstacles(map, Box{{1.0, 1.0}, {5.0, 4.0}}, {{{2.5, 2.5}, "seed"}}, "test");
  EXPECT_EQ(obstacles.stats.window_width, 4);
  EXPECT_EQ(obstacles.stats.window_height, 3);
  EXPECT_EQ(obstacles.stats.free_region_cells, 2);  // the 2 x 1 interior
}

}  // namespace
}  // namespace certnav
