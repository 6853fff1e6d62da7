// `certnav approx` end to end: outputs carry the contract fields (DESIGN §5), covers of scenes and of
// bare ROS maps are certified, and the same input gives the same bytes.
#include "test_utilities/run_certnav.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>

#include <fstream>

namespace certnav {
namespace {

using test::run_certnav;
using test::TempDir;

nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

using test::read_text;

constexpr const char* kScene = R"({
  "name": "two-rooms",
  "workspace": {"min": [0, 0], "max": [10, 10]},
  "obstacles": {
    "polygons": [{"outer": [[4, 4], [6, 4], [6, 6], [4, 6]], "holes": [[[4.5, 4.5], [4.5, 5.5], [5.5, 5.5], [5.5, 4.5]]]},
                 {"outer": [[1, 6], [2, 8], [0.5, 9]]}],
    "circles": [{"center": [8, 2], "radius_m": 0.7}]
  },
  "robots": [{"radius_m": 0.3, "start": [1, 1], "goal": [9, 9]}]
})";

TEST(ApproxCommand, WritesTheContractFieldsForAScene) {
  TempDir dir;
  const auto scene = dir.write("s.json", kScene);
  const auto result = run_certnav({"approx", scene.string(), "--epsilon", "0.05", "--out", (dir / "out").string()});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const nlohmann::json a = read_json(dir / "out" / "approx.json");
  EXPECT_EQ(a["epsilon_m"], 0.05);
  EXPECT_EQ(a["coverage"], "certified");
  EXPECT_LE(a["hausdorff_bound_m"].get<double>(), 0.05);
  EXPECT_EQ(a["disc_count"].get<std::size_t>(), a["discs"].size());
  EXPECT_EQ(a["discs"][0].size(), 3U);  // [x, y, r]
  EXPECT_EQ(a["obstacles"].size(), 2U);
  EXPECT_EQ(a["obstacles"][0]["holes"].size(), 1U);
  EXPECT_GT(a["free_area_lost_m2"].get<double>(), 0.0);
  EXPECT_GT(a["sigma_tilde_o_m"].get<double>(), 0.0);
  EXPECT_EQ(a["robot_radius_m"], 0.3);
  const std::string svg = read_text(dir / "out" / "approx.svg");
  EXPECT_EQ(svg.rfind("<?xml", 0), 0U);
  EXPECT_NE(svg.find("<circle"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "scene.resolved.json"));
}

TEST(ApproxCommand, ResolvedSceneRecordsEveryParameter) {
  TempDir dir;
  const auto scene = dir.write("s.json", kScene);
  ASSERT_EQ(run_certnav({"approx", scene.string(), "--out", (dir / "out").string()}).exit_code, 0);
  const nlohmann::json r = read_json(dir / "out" / "scene.resolved.json");
  EXPECT_EQ(r["parameters"]["field"]["k_goal"], 0.3);  // (edition 3 of the defaults)
  EXPECT_EQ(r["parameters"]["field"]["k_velocity"], 10.0);
  EXPECT_EQ(r["parameters"]["ppc"]["k"], 0.5);
  EXPECT_EQ(r["parameters"]["ppc"]["k_v"], 0.5);
  EXPECT_EQ(r["parameters"]["approx"]["epsilon_m"], 0.05);
  EXPECT_TRUE(r.contains("resolved"));
}

TEST(ApproxCommand, CertifiesABareRosMapItHasNeverSeen) {
  TempDir dir;
  // A room with an L-shaped wall, a pillar, speckle and an unknown corner, at 5 cm.
  std::vector<std::string> rows(40, std::string(60, '.'));
  for (auto& row : rows) row.front() = row.back() = '#';
  rows.front() = rows.back() = std::string(60, '#');
  for (int i = 10; i < 40; ++i) rows[20][static_cast<std::size_t>(i)] = '#';
  for (int j = 5; j < 20; ++j) rows[static_cast<std::size_t>(j)][40] = '#';
  rows[30][15] = rows[31][16] = '#';
  for (int j = 1; j < 6; ++j) rows[static_cast<std::size_t>(j)].replace(50, 9, std::string(9, '?'));
  dir.write("room.pgm", test::pgm_from_rows(rows));
  const auto yaml = dir.write("room.yaml", test::map_yaml("room.pgm", 0.05, -1.0, 2.0));
  const auto result = run_certnav(
      {"approx", yaml.string(), "--epsilon", "0.02", "--robot-radius", "0.2", "--out", (dir / "out").string()});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const nlohmann::json a = read_json(dir / "out" / "approx.json");
  EXPECT_EQ(a["coverage"], "certified");
  EXPECT_LE(a["hausdorff_bound_m"].get<double>(), 0.02);
  EXPECT_LT(a["disc_count"].get<long>(), a["naive_disc_count"].get<long>());
  EXPECT_TRUE(a.contains("sigma_tilde_o_m"));
}

TEST(ApproxCommand, AnObstacleFreeSceneNeedsNoDisc) {
  TempDir dir;
  const auto scene = dir.write("s.json", R"({"workspace": {"min": [0, 0], "max": [4, 3]},
      "robots": [{"radius_m": 0.3, "start": [1, 1], "goal": [3, 2]}]})");
  const auto result = run_certnav({"approx", scene.string(), "--out", (dir / "out").string()});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const nlohmann::json a = read_json(dir / "out" / "approx.json");
  EXPECT_EQ(a["disc_count"], 0);
  EXPECT_EQ(a["coverage"], "certified");
  EXPECT_EQ(a["free_area_lost_m2"], 0.0);
}

TEST(ApproxCommand, AnOutputPathThatIsAFileIsBadInputRefusedBeforeAnyWork) {
  TempDir dir;
  const auto scene = dir.write("s.json", kScene);
  const auto taken = dir.write("taken", "mine\n");
  const auto result = run_certnav({"approx", scene.string(), "--out", taken.string()});
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("--out"), std::string::npos) << result.output;
  EXPECT_EQ(result.output.find("importing"), std::string::npos) << result.output;  // no work was done
  EXPECT_EQ(read_text(taken), "mine\n");
}

TEST(ApproxCommand, SameInputSameBytes) {
  TempDir dir;
  const auto scene = dir.write("s.json", kScene);
  ASSERT_EQ(run_certnav({"approx", scene.string(), "--out", (dir / "a").string()}).exit_code, 0);
  ASSERT_EQ(run_certnav({"approx", scene.string(), "--out", (dir / "b").string()}).exit_code, 0);
  nlohmann::json a = read_json(dir / "a" / "approx.json");
  nlohmann::json b = read_json(dir / "b" / "approx.json");
  a.erase("timing_s");
  b.erase("timing_s");
  EXPECT_EQ(a.dump(), b.dump());
  EXPECT_EQ(read_text(dir / "a" / "approx.svg"), read_text(dir / "b" / "approx.svg"));
}

}  // namespace
}  // namespace certnav

namespace certnav {
namespace {

// Every bundled scene is valid with its first 5/10/15 robots (4/8/12 for Scene 1) and its obstacles get
// a certified cover with bound ≤ ε.
class BundledScene : public ::testing::TestWithParam<const char*> {};

TEST_P(BundledScene, IsValidAndItsCoverIsCertified) {
  test::TempDir dir;
  const std::string scene = std::string(CERTNAV_SCENES_DIR) + "/" + GetParam();
  const bool scene1 = std::string(GetParam()) == "scene1.json";
  for (const char* n : scene1 ? std::vector<const char*>{"4", "8", "12"} : std::vector<const char*>{"5", "10", "15"}) {
    const auto check = test::run_certnav({"scene", "check", scene, "--robots", n});
    EXPECT_EQ(check.exit_code, 0) << n << " robots: " << check.output;
  }
  const auto result = test::run_certnav({"approx", scene, "--out", (dir / "out").string()});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const nlohmann::json a = read_json(dir / "out" / "approx.json");
  EXPECT_EQ(a["coverage"], "certified");
  EXPECT_LE(a["hausdorff_bound_m"].get<double>(), a["epsilon_m"].get<double>());
  EXPECT_GT(a["sigma_tilde_o_m"].get<double>(), 0.0);
}

// The summary line compares the cover's disc count with the naive cover's in the right direction: Willow
// Garage at ε = 0.02 m needs more discs than one per boundary pixel, Scene 1's polygons as many.
TEST(ApproxCommand, SaysMoreDiscsWhereTheCoverHasMoreThanTheNaiveOne) {
  test::TempDir dir;
  const auto willow =
      test::run_certnav({"approx", "willow-garage", "--epsilon", "0.02", "--out", (dir / "w").string()});
  ASSERT_EQ(willow.exit_code, 0) << willow.output;
  const nlohmann::json a = read_json(dir / "w" / "approx.json");
  ASSERT_GT(a["disc_count"].get<long>(), a["naive_disc_count"].get<long>());
  EXPECT_NE(willow.output.find("x more)"), std::string::npos) << willow.output;
  EXPECT_EQ(willow.output.find("fewer"), std::string::npos) << willow.output;
  const auto scene1 = test::run_certnav({"approx", "scene1", "--out", (dir / "s").string()});
  EXPECT_NE(scene1.output.find("(naive 5, as many)"), std::string::npos) << scene1.output;
}

INSTANTIATE_TEST_SUITE_P(Scenes, BundledScene,
                         ::testing::Values("scene1.json", "willow-garage.json", "mit-building31.json",
                                           "mit-stata-basement.json", "ut-gdc-3ne.json"));

// The embedded default: a certified cover, a solved hybrid run with at least one certified escape that
// the offline check accepts, and the report that shows both; it prints where the report is.
TEST(DemoCommand, CoverHybridRunCheckAndReportOfABundledFloorPlan) {
  test::TempDir dir;
  const auto result = test::run_certnav({"demo", "--out", (dir / "demo").string()});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(read_json(dir / "demo" / "approx" / "approx.json")["coverage"], "certified");
  const auto summary = read_json(dir / "demo" / "run" / "summary.json");
  EXPECT_EQ(summary["status"], "success");
  EXPECT_EQ(summary["method"], "hybrid");
  ASSERT_GE(summary["escapes"].get<int>(), 1);
  EXPECT_EQ(read_json(dir / "demo" / "run" / summary["certificates"][0].get<std::string>())["verdict"], "certified");
  EXPECT_TRUE(std::regex_search(result.output, std::regex(R"(check: (\d+) of \1 claims hold)"))) << result.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "demo" / "report" / "figures" / "approx0-cover.svg"));
  EXPECT_TRUE(std::filesystem::exists(dir / "demo" / "report" / "figures" / "run1-scene.svg"));
  EXPECT_NE(result.output.find("report/index.html"), std::string::npos);
}

}  // namespace
}  // namespace certnav
