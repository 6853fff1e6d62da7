// Import of ROS maps: classification, the free-region rule and exact polygonization.
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/map_obstacles.hpp"
#include "certnav/lib/obstacle_geometry.hpp"
#include "certnav/lib/occupancy_map.hpp"
#include "certnav/lib/world.hpp"
#include "certnav/sim/run_outputs.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>
#include <stb/stb_image_write.h>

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
           {map_yaml("m.pgm", 1.0) + "mode: {a: 1}\n", "mode"},
           {"image: [1, 2]\nresolution: 1\norigin: [0, 0, 0]\n", "image"}}) {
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
  const OccupancyMap map = load(dir, {"######", "#....#", "#.#..#", "#....#", "#....#", "######"});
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
  std::sort(hole.begin(), hole.end(),
            [](const Vec2& a, const Vec2& b) { return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y(); });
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
  const OccupancyMap map = load(dir, {"########", "#....#.#", "#....###", "#.#....#", "#......#", "########"});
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
  const OccupancyMap map = load(dir, {"######", "#....#", "#.#..#", "#..#.#", "#....#", "######"});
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
  const MapObstacles obstacles =
      extract_map_obstacles(map, Box{{1.0, 1.0}, {5.0, 4.0}}, {{{2.5, 2.5}, "seed"}}, "test");
  EXPECT_EQ(obstacles.stats.window_width, 4);
  EXPECT_EQ(obstacles.stats.window_height, 3);
  EXPECT_EQ(obstacles.stats.free_region_cells, 2);  // the 2 x 1 interior
}

// A map_server YAML whose yaw, negate and mode are written as given ("" leaves a field out).
std::string header_yaml(const std::string& image, const std::string& yaw, const std::string& negate,
                        const std::string& mode = "") {
  std::string text = "image: " + image + "\nresolution: 1\norigin: [2, 3, " + yaw + "]\n";
  if (!negate.empty()) text += "negate: " + negate + "\n";
  text += "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  if (!mode.empty()) text += "mode: " + mode + "\n";
  return text;
}

// A PNG of `channels` 8-bit channels (2: grey + alpha, 4: RGBA), pixels given row by row from the top.
void write_png(const TempDir& dir, const std::string& name, int width, int height, int channels,
               const std::vector<unsigned char>& pixels) {
  ASSERT_EQ(pixels.size(), static_cast<std::size_t>(width * height * channels));
  ASSERT_NE(stbi_write_png((dir / name).c_str(), width, height, channels, pixels.data(), width * channels), 0);
}

InputError load_error(const std::string& yaml) {
  try {
    load_ros_map(yaml);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << yaml << " was accepted";
  return InputError("", "", "");
}

TEST(OccupancyMap, ANonZeroYawIsIgnoredWithAWarningThatSaysSo) {
  TempDir dir;
  dir.write("m.pgm", pgm_from_rows({"#.", ".."}));
  const OccupancyMap map = load_ros_map(dir.write("m.yaml", header_yaml("m.pgm", "3.14", "0")).string());
  EXPECT_EQ(map.header.origin_yaw_rad, 3.14);
  EXPECT_EQ(map.at(0, 1), CellState::kOccupied);  // unrotated: the image's top-left is still the top-left
  ASSERT_EQ(map.header.warnings.size(), 1U);
  EXPECT_EQ(map.header.warnings[0],
            "origin yaw 3.14 rad ignored: certnav uses the map unrotated, as nav2's costmap does; RViz draws it "
            "rotated, so pick starts and goals in the unrotated frame (x right, y up from origin [2, 3])");
  for (const char* zero : {"0", "0.0", "-0.0"}) {
    const OccupancyMap flat = load_ros_map(dir.write("m.yaml", header_yaml("m.pgm", zero, "0")).string());
    EXPECT_TRUE(flat.header.warnings.empty()) << zero;
  }
}

// The warning reaches the sink before the robot checks run (a start picked in RViz's rotated frame
// fails them), stays in World::warnings and appears in the resolved JSON only when there is one.
TEST(World, TheYawWarningIsHeardBeforeTheRobotChecksAndRecordedOnlyWhenThereIsOne) {
  TempDir dir;
  dir.write("m.pgm", pgm_from_rows({"#####", "#...#", "#...#", "#####"}));
  Scene scene = scene_from_ros_map(dir.write("m.yaml", header_yaml("m.pgm", "-1.5", "0")).string());
  std::vector<std::string> heard;
  const WarningSink sink = [&heard](const std::string& w) { heard.push_back(w); };
  const World world = build_world(scene, {}, sink);
  ASSERT_EQ(heard.size(), 1U);
  EXPECT_EQ(world.warnings, heard);
  EXPECT_EQ(world_to_json(world)["warnings"], nlohmann::json(heard));

  scene.robots.push_back({0.2, {2.5, 3.5}, {4.5, 4.5}, ""});  // the start is in a wall (origin [2, 3])
  heard.clear();
  EXPECT_THROW(build_world(scene, {}, sink), InputError);
  EXPECT_EQ(heard.size(), 1U);

  const Scene flat = scene_from_ros_map(dir.write("m.yaml", header_yaml("m.pgm", "0", "0")).string());
  EXPECT_FALSE(world_to_json(build_world(flat)).contains("warnings"));
}

TEST(RunSummary, CarriesTheWorldsWarningsOnlyWhenThereAreAny) {
  TempDir dir;
  dir.write("m.pgm", pgm_from_rows({"#####", "#...#", "#...#", "#####"}));
  const Scene yawed = scene_from_ros_map(dir.write("y.yaml", header_yaml("m.pgm", "3.14", "0")).string());
  const Scene flat = scene_from_ros_map(dir.write("f.yaml", header_yaml("m.pgm", "0", "0")).string());
  const World yawed_world = build_world(yawed);
  const nlohmann::json with = to_json(run_summary(yawed, yawed_world, SimulationResult{}, RunDescription{}));
  EXPECT_EQ(with[summary_fields::kWarnings], nlohmann::json(yawed_world.warnings));
  const nlohmann::json without = to_json(run_summary(flat, build_world(flat), SimulationResult{}, RunDescription{}));
  EXPECT_FALSE(without.contains(summary_fields::kWarnings));
}

TEST(OccupancyMap, NegateIsZeroOneTrueOrFalse) {
  TempDir dir;
  dir.write("m.pgm", pgm_from_rows({"#."}));
  for (const auto& [text, negate] : std::vector<std::pair<std::string, bool>>{
           {"0", false}, {"1", true}, {"true", true}, {"false", false}, {"True", true}, {"FALSE", false}}) {
    const OccupancyMap map = load_ros_map(dir.write("m.yaml", header_yaml("m.pgm", "0", text)).string());
    EXPECT_EQ(map.header.negate, negate) << text;
    // With negate black is free and white occupied.
    EXPECT_EQ(map.at(0, 0), negate ? CellState::kFree : CellState::kOccupied) << text;
  }
  EXPECT_FALSE(load_ros_map(dir.write("m.yaml", header_yaml("m.pgm", "0", "")).string()).header.negate);
}

TEST(OccupancyMap, AnyOtherNegateIsAnInputErrorNamingTheFileTheFieldAndTheAcceptedValues) {
  TempDir dir;
  dir.write("m.pgm", pgm_from_rows({"#."}));
  for (const std::string text : {"2", "-1", "0.5", "yes", "on", "\"\"", "[0]", "{a: 1}"}) {
    const std::string yaml = dir.write("m.yaml", header_yaml("m.pgm", "0", text)).string();
    const InputError e = load_error(yaml);
    EXPECT_EQ(e.file(), yaml) << text;
    EXPECT_EQ(e.field(), "negate") << text;
    EXPECT_EQ(e.expected(), "0, 1, true or false") << text;
  }
}

// A room whose middle column is white: opaque, it joins the free space; fully transparent, it is
// unknown (trinary: (3·255 + 0)/4 = 191.25, p = 0.25) and so obstacle.
TEST(MapObstacles, AFullyTransparentWhiteBandIsObstacleWhereTheSameBandOpaqueIsFree) {
  for (const int band_alpha : {0, 255}) {
    TempDir dir;
    std::vector<unsigned char> pixels;  // grey + alpha
    for (int row = 0; row < 5; ++row) {
      for (int col = 0; col < 7; ++col) {
        const bool wall = row == 0 || row == 4 || col == 0 || col == 6;
        pixels.push_back(wall ? 0U : 255U);
        pixels.push_back(static_cast<unsigned char>(col == 3 && !wall ? band_alpha : 255));
      }
    }
    write_png(dir, "m.png", 7, 5, 2, pixels);
    const OccupancyMap map = load_ros_map(dir.write("m.yaml", header_yaml("m.png", "0", "0")).string());
    EXPECT_EQ(map.at(3, 2), band_alpha == 0 ? CellState::kUnknown : CellState::kFree);
    // Origin [2, 3]: cell (col, row), row 0 at the bottom, is [2 + col, 3 + col] x [3 + row, 4 + row].
    const MapObstacles obstacles = extract_map_obstacles(map, std::nullopt, {{{3.5, 4.5}, "seed"}}, "test");
    const ObstacleGeometry geometry({}, {}, obstacles);
    EXPECT_EQ(geometry.contains({5.5, 5.5}), band_alpha == 0) << band_alpha;
    EXPECT_EQ(geometry.contains({6.5, 5.5}), band_alpha == 0) << "cut off by the band";
    EXPECT_FALSE(geometry.contains({4.5, 5.5}));
  }
}

// Trinary: the shade is (R + G + B + A)/4, a grey pixel counting as R = G = B, not rounded. White at
// alpha 56 is 205.25, p = 0.19510 < 0.196: free (rounded to 205 it would be unknown); at alpha 55 it is
// 205, p = 0.19608: unknown. Black stays occupied however transparent.
TEST(OccupancyMap, TrinaryAveragesAlphaInAsAFourthChannelUnrounded) {
  TempDir dir;
  write_png(dir, "g.png", 4, 1, 2, {255, 56, 255, 55, 0, 0, 0, 255});
  const OccupancyMap grey = load_ros_map(dir.write("g.yaml", header_yaml("g.png", "0", "0")).string());
  EXPECT_EQ(grey.at(0, 0), CellState::kFree);
  EXPECT_EQ(grey.at(1, 0), CellState::kUnknown);
  EXPECT_EQ(grey.at(2, 0), CellState::kOccupied);
  EXPECT_EQ(grey.at(3, 0), CellState::kOccupied);
  // RGBA: (255 + 255 + 255 + 56)/4 as well, and (255 + 0 + 255 + 255)/4 = 191.25: unknown.
  write_png(dir, "c.png", 2, 1, 4, {255, 255, 255, 56, 255, 0, 255, 255});
  const OccupancyMap colour = load_ros_map(dir.write("c.yaml", header_yaml("c.png", "0", "0")).string());
  EXPECT_EQ(colour.at(0, 0), CellState::kFree);
  EXPECT_EQ(colour.at(1, 0), CellState::kUnknown);
}

// Scale: any pixel not fully opaque is unknown; an opaque one is classified on R, G, B alone; values
// between the thresholds (nav2: an intermediate occupancy) are unknown, as in trinary.
TEST(OccupancyMap, ScaleMakesEveryPixelNotFullyOpaqueUnknown) {
  TempDir dir;
  // Opaque white, white at alpha 254, black at alpha 254, opaque black, opaque grey 150 (p = 0.41).
  write_png(dir, "m.png", 5, 1, 4,
            {255, 255, 255, 255, 255, 255, 255, 254, 0, 0, 0, 254, 0, 0, 0, 255, 150, 150, 150, 255});
  const OccupancyMap scale = load_ros_map(dir.write("s.yaml", header_yaml("m.png", "0", "0", "scale")).string());
  EXPECT_EQ(scale.at(0, 0), CellState::kFree);
  EXPECT_EQ(scale.at(1, 0), CellState::kUnknown);
  EXPECT_EQ(scale.at(2, 0), CellState::kUnknown);
  EXPECT_EQ(scale.at(3, 0), CellState::kOccupied);
  EXPECT_EQ(scale.at(4, 0), CellState::kUnknown);
  // The same pixels in trinary: alpha 254 barely moves the average.
  const OccupancyMap trinary = load_ros_map(dir.write("t.yaml", header_yaml("m.png", "0", "0", "trinary")).string());
  EXPECT_EQ(trinary.at(1, 0), CellState::kFree);
  EXPECT_EQ(trinary.at(2, 0), CellState::kOccupied);
  EXPECT_EQ(trinary.at(4, 0), CellState::kUnknown);
}

// Raw: the value is the occupancy in percent (over 100: unknown), thresholded like the other modes;
// negate plays no part (as in nav2), which the import says.
TEST(OccupancyMap, RawReadsPercentsIgnoresNegateAndOtherModesAreAnInputError) {
  TempDir dir;
  const std::vector<unsigned char> values{0, 10, 19, 20, 50, 65, 66, 100, 101, 255};
  dir.write("m.pgm", "P5\n10 1\n255\n" + std::string(values.begin(), values.end()));
  const std::vector<CellState> expected{
      CellState::kFree,    CellState::kFree,     CellState::kFree,     CellState::kUnknown, CellState::kUnknown,
      CellState::kUnknown, CellState::kOccupied, CellState::kOccupied, CellState::kUnknown, CellState::kUnknown};
  for (const char* negate : {"0", "1"}) {
    const OccupancyMap map = load_ros_map(dir.write("m.yaml", header_yaml("m.pgm", "0", negate, "raw")).string());
    EXPECT_EQ(map.cells, expected) << negate;
    EXPECT_EQ(map.header.warnings.size(), std::string(negate) == "1" ? 1U : 0U);
  }
  const std::string yaml = dir.write("m.yaml", header_yaml("m.pgm", "0", "0", "probability")).string();
  const InputError e = load_error(yaml);
  EXPECT_EQ(e.field(), "mode");
  EXPECT_EQ(e.expected(), "\"trinary\", \"scale\" or \"raw\"");
}

}  // namespace
}  // namespace certnav
