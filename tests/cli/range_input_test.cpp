// Numbers outside the world's range (lib/include/certnav/lib/world_limits.hpp) through the command line:
// a map of nanometre cells that hung the disc placement, an origin at 1e308 that ended as an internal
// error, scene coordinates at 1e308 — each refused with exit 2 naming the file and the field, nothing
// written; and maps at the edges of the range imported and covered.
#include "test_utilities/run_certnav.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace certnav {
namespace {

namespace fs = std::filesystem;
using test::pgm_from_rows;
using test::run_certnav;
using test::TempDir;

// A 12 x 10 room with a pillar, and its YAML with the header values exactly as given.
fs::path room_map(const TempDir& dir, const std::string& resolution, const std::string& origin) {
  std::vector<std::string> rows(10, "#..........#");
  rows.front() = rows.back() = std::string(12, '#');
  rows[4] = rows[5] = "#....##....#";
  dir.write("m.pgm", pgm_from_rows(rows));
  return dir.write("m.yaml", "image: m.pgm\nresolution: " + resolution + "\norigin: " + origin +
                                 "\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
}

void expect_refused(const std::vector<std::string>& args, const fs::path& out,
                    const std::vector<std::string>& needles) {
  const auto r = run_certnav(args);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  for (const auto& needle : needles)
    EXPECT_NE(r.output.find(needle), std::string::npos) << "missing '" << needle << "' in: " << r.output;
  EXPECT_FALSE(fs::exists(out) && !fs::is_empty(out)) << "something was written to " << out;
}

TEST(RangeInput, AMapOfNanometreCellsIsRefusedBeforeAnyDiscIsPlaced) {
  TempDir dir;
  const auto yaml = room_map(dir, "1e-9", "[0, 0, 0]");
  expect_refused({"approx", yaml.string(), "--out", (dir / "out").string()}, dir / "out",
                 {"m.yaml: resolution: expected a number >= 1e-06", "got 1e-09"});
}

TEST(RangeInput, AnOriginAt1e308IsBadInputNotAnInternalError) {
  TempDir dir;
  expect_refused({"approx", room_map(dir, "0.05", "[1e308, 0, 0]").string(), "--out", (dir / "out").string()},
                 dir / "out", {"m.yaml: origin[0]: expected a coordinate within ±1000000 m", "got 1e+308"});
  expect_refused({"approx", room_map(dir, "0.05", "[0, -1e308, 0]").string(), "--out", (dir / "out").string()},
                 dir / "out", {"m.yaml: origin[1]: ", "got -1e+308"});
}

TEST(RangeInput, ACellTheCoversEpsilonCannotWorkWithIsRefusedNamingBoth) {
  TempDir dir;
  const auto yaml = room_map(dir, "0.05", "[0, 0, 0]");
  // 0.05 m cells against ε = 1e-4 m: 125 pieces an edge; against ε = 10 m: 200 cells of search window a side.
  for (const auto& [epsilon, printed] : std::vector<std::array<std::string, 2>>{{"1e-4", "0.0001"}, {"10", "10"}}) {
    expect_refused({"approx", yaml.string(), "--epsilon", epsilon, "--out", (dir / "out").string()}, dir / "out",
                   {"m.yaml: resolution: expected a cell from epsilon/32", "epsilon = " + printed + " m", "got 0.05"});
  }
  expect_refused({"approx", yaml.string(), "--epsilon", "1e-300", "--out", (dir / "out").string()}, dir / "out",
                 {"--epsilon: expected a number in [1e-06, 10] metres"});
}

TEST(RangeInput, MapsAtTheEdgesOfTheRangeAreCovered) {
  TempDir dir;
  // The finest cell with an ε it allows (the free-area estimate's lattice once spanned a metre around the
  // map: 10¹³ points of 2.5e-7 m, an internal error), and a coarse map in a corner of the world.
  for (const auto& [resolution, origin, epsilon] : std::vector<std::array<std::string, 3>>{
           {"1e-6", "[-1e6, -1e6, 0]", "3.2e-5"}, {"3.2", "[999960, 999960, 0]", "0.05"}}) {
    const auto out = dir / ("out-" + resolution);
    const auto r = run_certnav(
        {"approx", room_map(dir, resolution, origin).string(), "--epsilon", epsilon, "--out", out.string()});
    EXPECT_EQ(r.exit_code, 0) << resolution << ": " << r.output;
    EXPECT_TRUE(fs::exists(out / "approx.json")) << r.output;
  }
}

// Every coordinate of a scene at 1e308, one at a time, through the commands that read scenes.
TEST(RangeInput, SceneCoordinatesAt1e308AreRefusedNamingTheField) {
  const std::string room = R"({
    "workspace": {"min": [WS_MIN, 0], "max": [10, 10]},
    "obstacles": {"polygons": [{"outer": [[4, 4], [POLY, 4], [6, 6], [4, 6]], "holes": [[[4.5, 4.5], [4.5, HOLE], [5, 5]]]}],
                  "circles": [{"center": [CIRCLE, 2], "radius_m": RADIUS}]},
    "robots": [{"radius_m": 0.3, "start": [START, 1], "goal": [GOAL, 9]}]
  })";
  const std::vector<std::array<std::string, 3>> cases{{"WS_MIN", "0", "workspace.min"},
                                                      {"POLY", "6", "obstacles.polygons[0].outer[1]"},
                                                      {"HOLE", "5.5", "obstacles.polygons[0].holes[0][1]"},
                                                      {"CIRCLE", "2", "obstacles.circles[0].center"},
                                                      {"RADIUS", "0.5", "obstacles.circles[0].radius_m"},
                                                      {"START", "1", "robots[0].start"},
                                                      {"GOAL", "9", "robots[0].goal"}};
  const auto scene_with = [&](const std::string& extreme) {
    std::string text = room;
    for (const auto& [marker, fine, field] : cases) {
      text.replace(text.find(marker), marker.size(), marker == extreme ? "1e308" : fine);
    }
    return text;
  };
  {
    TempDir dir;  // the scene itself is sound
    EXPECT_EQ(run_certnav({"scene", "check", dir.write("s.json", scene_with("")).string()}).exit_code, 0);
  }
  for (const auto& [marker, fine, field] : cases) {
    TempDir dir;
    const auto scene = dir.write("s.json", scene_with(marker)).string();
    const auto out = dir / "out";
    const std::vector<std::string> needles{"s.json: " + field + ": expected ", "1e+308"};
    expect_refused({"approx", scene, "--out", out.string()}, out, needles);
    expect_refused({"simulate", scene, "--timeout", "1", "--out", out.string()}, out, needles);
    expect_refused({"scene", "check", scene, "--out", out.string()}, out, needles);
  }
}

TEST(RangeInput, AMapsCropAndSeedPointAt1e308AreRefusedNamingTheField) {
  TempDir dir;
  room_map(dir, "0.05", "[0, 0, 0]");
  for (const auto& [member, field] :
       std::vector<std::array<std::string, 2>>{{R"("crop": {"min": [0, 0], "max": [1e308, 0.5]})", "map.crop.max"},
                                               {R"("seed_point": [0.2, 1e308])", "map.seed_point"}}) {
    const auto scene = dir.write("s.json", R"({"map": {"yaml": "m.yaml", )" + member + "}}").string();
    expect_refused({"approx", scene, "--out", (dir / "out").string()}, dir / "out",
                   {"s.json: " + field + ": expected coordinates within ±1000000 m"});
  }
}

}  // namespace
}  // namespace certnav
