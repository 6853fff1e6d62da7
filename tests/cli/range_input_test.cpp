// Numbers outside the world's range (lib/include/certnav/lib/world_limits.hpp) through the command line:
// a map of nanometre cells that hung the disc placement, an origin at 1e308 that ended as an internal
// error — each refused with exit 2 naming the file and the field, nothing written; and maps at the edges
// of the range imported and covered.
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

}  // namespace
}  // namespace certnav
