// Bad input through the command line: exit code 2, a message naming the file and the field, and no
// output file written (DESIGN §5).
#include "test_utilities/run_certnav.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>

namespace certnav {
namespace {

using test::pgm_from_rows;
using test::run_certnav;
using test::TempDir;

constexpr const char* kRoom = R"({
  "workspace": {"min": [0, 0], "max": [10, 10]},
  "obstacles": {"polygons": [{"outer": [[4, 4], [6, 4], [6, 6], [4, 6]]}]},
  "robots": [ROBOTS]
})";

std::string room_with(const std::string& robots) {
  std::string text = kRoom;
  text.replace(text.find("ROBOTS"), 6, robots);
  return text;
}

// Runs `certnav approx FILE --out DIR/out` and checks the bad-input contract.
void expect_bad_input(const TempDir& dir, const std::filesystem::path& input, const std::vector<std::string>& needles) {
  const auto result = run_certnav({"approx", input.string(), "--out", (dir / "out").string()});
  EXPECT_EQ(result.exit_code, 2) << result.output;
  for (const auto& needle : needles)
    EXPECT_NE(result.output.find(needle), std::string::npos) << "missing '" << needle << "' in: " << result.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "approx.json")) << "a partial output was written";
  EXPECT_EQ(result.output.find("internal error"), std::string::npos) << result.output;
}

constexpr const char* kGood = R"({"radius_m": 0.3, "start": [1, 1], "goal": [9, 9]})";

TEST(BadInput, MalformedJson) {
  TempDir dir;
  expect_bad_input(dir, dir.write("s.json", R"({"workspace": {"min": [0, 0], "max": [10, 10]},)"),
                   {"s.json", "line 1", "JSON"});
}

TEST(BadInput, MissingField) {
  TempDir dir;
  expect_bad_input(dir, dir.write("s.json", room_with(R"({"start": [1, 1], "goal": [9, 9]})")),
                   {"s.json", "robots[0].radius_m", "missing"});
}

TEST(BadInput, MisspeltField) {
  TempDir dir;
  // (the misspelt key named, with the required one it stands for, not only "radius_m is missing")
  expect_bad_input(dir, dir.write("s.json", room_with(R"({"raduis_m": 0.3, "start": [1, 1], "goal": [9, 9]})")),
                   {"s.json: robots[0].raduis_m: expected a known field, got unknown key \"raduis_m\" (did you mean "
                    "\"radius_m\"? it is required and missing)"});
  // Beside the key it resembles, a key is only unknown.
  expect_bad_input(
      dir, dir.write("t.json", room_with(R"({"raduis_m": 0.3, "radius_m": 0.3, "start": [1, 1], "goal": [9, 9]})")),
      {"t.json: robots[0].raduis_m: expected a known field, got unknown key \"raduis_m\" (misspelt or misplaced?)"});
}

TEST(BadInput, MistypedField) {
  TempDir dir;
  expect_bad_input(dir, dir.write("s.json", room_with(R"({"radius_m": "big", "start": [1, 1], "goal": [9, 9]})")),
                   {"robots[0].radius_m", "expected a number"});
}

TEST(BadInput, NegativeRadius) {
  TempDir dir;
  expect_bad_input(dir, dir.write("s.json", room_with(R"({"radius_m": -0.3, "start": [1, 1], "goal": [9, 9]})")),
                   {"robots[0].radius_m", "> 0"});
}

TEST(BadInput, ZeroRadius) {
  TempDir dir;
  expect_bad_input(dir, dir.write("s.json", room_with(R"({"radius_m": 0, "start": [1, 1], "goal": [9, 9]})")),
                   {"robots[0].radius_m", "> 0"});
}

TEST(BadInput, InfiniteNumber) {
  TempDir dir;
  expect_bad_input(dir, dir.write("s.json", room_with(R"({"radius_m": 0.3, "start": [1e999, 1], "goal": [9, 9]})")),
                   {"s.json", "finite numbers", "1e999"});
}

TEST(BadInput, NanLiteralIsMalformedJson) {
  TempDir dir;
  expect_bad_input(dir, dir.write("s.json", room_with(R"({"radius_m": NaN, "start": [1, 1], "goal": [9, 9]})")),
                   {"s.json", "JSON"});
}

TEST(BadInput, StartInsideAnObstacle) {
  TempDir dir;
  expect_bad_input(dir, dir.write("s.json", room_with(R"({"radius_m": 0.3, "start": [5, 5], "goal": [9, 9]})")),
                   {"robots[0].start", "clear of every obstacle"});
}

TEST(BadInput, StartDiscTouchingAnObstacle) {
  TempDir dir;
  expect_bad_input(dir, dir.write("s.json", room_with(R"({"radius_m": 0.3, "start": [3.8, 5], "goal": [9, 9]})")),
                   {"robots[0].start", "clear of every obstacle"});
}

TEST(BadInput, GoalInsideAnObstacle) {
  TempDir dir;
  expect_bad_input(dir, dir.write("s.json", room_with(R"({"radius_m": 0.3, "start": [1, 1], "goal": [4.5, 4.5]})")),
                   {"robots[0].goal"});
}

TEST(BadInput, OverlappingStarts) {
  TempDir dir;
  expect_bad_input(
      dir,
      dir.write("s.json", room_with(std::string(kGood) + R"(, {"radius_m": 0.3, "start": [1.5, 1], "goal": [1, 9]})")),
      {"robots[1].start", "overlapping robot 0"});
}

TEST(BadInput, GoalsCloserThanThePapersSeparation) {
  TempDir dir;
  // ‖g_0 − g_1‖ = 0.65 < r_0 + r_1 + ν = 0.7.
  expect_bad_input(
      dir,
      dir.write("s.json", room_with(std::string(kGood) + R"(, {"radius_m": 0.3, "start": [1, 9], "goal": [9, 8.35]})")),
      {"robots[1].goal", "paper"});
}

TEST(BadInput, GoalTooCloseToAWall) {
  TempDir dir;
  // dist(goal, O) = 0.35 < r + ν_o = 0.4.
  expect_bad_input(dir, dir.write("s.json", room_with(R"({"radius_m": 0.3, "start": [1, 1], "goal": [6.35, 5]})")),
                   {"robots[0].goal", "nu_o"});
}

TEST(BadInput, RobotOutsideTheWorkspace) {
  TempDir dir;
  expect_bad_input(dir, dir.write("s.json", room_with(R"({"radius_m": 0.3, "start": [0.1, 1], "goal": [9, 9]})")),
                   {"robots[0].start", "workspace"});
}

TEST(BadInput, SelfIntersectingPolygon) {
  TempDir dir;
  expect_bad_input(dir, dir.write("s.json", R"({"workspace": {"min": [0, 0], "max": [10, 10]},
      "obstacles": {"polygons": [{"outer": [[4, 4], [6, 6], [6, 4], [4, 6]]}]}})"),
                   {"obstacles.polygons[0].outer", "simple"});
}

TEST(BadInput, UnknownParameter) {
  TempDir dir;
  expect_bad_input(dir, dir.write("s.json", R"({"workspace": {"min": [0, 0], "max": [10, 10]},
      "parameters": {"field": {"k_goal": 0.01, "k_gaol": 2}}})"),
                   {"parameters.field.k_gaol", "unknown key \"k_gaol\""});
  // An optional key misspelt: the nearest key its section has.
  expect_bad_input(dir, dir.write("t.json", R"({"workspace": {"min": [0, 0], "max": [10, 10]},
      "parameters": {"executive": {"timeout_sec": 30}}})"),
                   {"t.json: parameters.executive.timeout_sec: expected a known field, got unknown key "
                    "\"timeout_sec\" (did you mean \"timeout_s\"?)"});
  expect_bad_input(dir, dir.write("u.json", R"({"workspace": {"min": [0, 0], "max": [10, 10]}, "paramters": {}})"),
                   {"u.json: paramters: expected a known field", "did you mean \"parameters\"?"});
}

TEST(BadInput, ParameterOutOfRange) {
  TempDir dir;
  expect_bad_input(dir, dir.write("s.json", R"({"workspace": {"min": [0, 0], "max": [10, 10]},
      "parameters": {"integrator": {"rtol": 5}}})"),
                   {"parameters.integrator.rtol", "in ["});
}

TEST(BadInput, ToleranceLooserThanTheCheckCarriesIsRefused) {
  // The check's replay and Lyapunov allowance scale with the scene's tolerances: a copy claiming 1e-4
  // would widen what it accepts 1e4-fold, so the scene is refused when read.
  TempDir dir;
  for (const char* field : {"rtol", "atol"}) {
    expect_bad_input(dir,
                     dir.write(std::string(field) + ".json",
                               std::string(R"({"workspace": {"min": [0, 0], "max": [10, 10]}, "parameters": )") +
                                   R"({"integrator": {")" + field + R"(": 1e-4}}})"),
                     {std::string("parameters.integrator.") + field, "in ["});
  }
}

TEST(BadInput, AFunnelSafetyFactorOfOneIsRefused) {
  // At 1 the funnel would reach MinClearance: DESIGN 1.4 needs tau < sigma~_o strictly.
  TempDir dir;
  expect_bad_input(dir, dir.write("s.json", R"({"workspace": {"min": [0, 0], "max": [10, 10]},
      "parameters": {"ppc": {"rho_safety_factor": 1}}})"),
                   {"parameters.ppc.rho_safety_factor", "strictly below 1"});
}

TEST(BadInput, MapYamlNamingAMissingImage) {
  TempDir dir;
  expect_bad_input(dir, dir.write("m.yaml", test::map_yaml("nowhere.pgm")), {"m.yaml", "image", "nowhere.pgm"});
}

TEST(BadInput, SceneNamingAMissingMapYamlSaysWhyItCannotBeOpened) {
  TempDir dir;
  expect_bad_input(
      dir, dir.write("s.json", R"({"map": {"yaml": "nowhere.yaml"}, "robots": []})"),
      {"nowhere.yaml: (file): expected a readable ROS map YAML file, got it cannot be opened: No such file "
       "or directory"});
}

TEST(BadInput, MapYamlWithoutResolution) {
  TempDir dir;
  dir.write("m.pgm", pgm_from_rows({"###", "#.#", "###"}));
  expect_bad_input(dir,
                   dir.write("m.yaml", "image: m.pgm\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n"),
                   {"m.yaml", "resolution", "missing"});
}

TEST(BadInput, MalformedMapYaml) {
  TempDir dir;
  expect_bad_input(dir, dir.write("m.yaml", "image: [unclosed\n"), {"m.yaml", "YAML"});
}

TEST(BadInput, TruncatedPgm) {
  TempDir dir;
  std::string pgm = pgm_from_rows({"#####", "#...#", "#####"});
  pgm.resize(pgm.size() - 4);
  dir.write("m.pgm", pgm);
  expect_bad_input(dir, dir.write("m.yaml", test::map_yaml("m.pgm")), {"m.pgm", "truncated"});
}

TEST(BadInput, CorruptPng) {
  TempDir dir;
  dir.write("m.png", std::string("\x89PNG\r\n\x1a\n", 8) + std::string(40, 'x'));
  expect_bad_input(dir, dir.write("m.yaml", test::map_yaml("m.png")), {"m.png"});
}

TEST(BadInput, TruncatedPng) {
  TempDir dir;
  // A valid 1 x 1 PNG header (IHDR) with the image data and end chunks cut off.
  const std::string header("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0\0\x01\0\0\0\x01\x08\x00\0\0\0\x3a\x7e\x9b\x55", 33);
  dir.write("m.png", header);
  expect_bad_input(dir, dir.write("m.yaml", test::map_yaml("m.png")), {"m.png"});
}

TEST(BadInput, AbsurdPgmHeader) {
  TempDir dir;
  dir.write("m.pgm", "P5\n100000 100000\n255\n" + std::string(16, '\0'));
  expect_bad_input(dir, dir.write("m.yaml", test::map_yaml("m.pgm")), {"m.pgm", "100000 x 100000"});
}

TEST(BadInput, AbsurdPngHeader) {
  TempDir dir;
  // IHDR claiming 100000 x 100000 (CRC left wrong: the size check comes first).
  const std::string header("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\x01\x86\xa0\0\x01\x86\xa0\x08\x00\0\0\0\0\0\0\0", 33);
  dir.write("m.png", header);
  expect_bad_input(dir, dir.write("m.yaml", test::map_yaml("m.png")), {"m.png"});
}

TEST(BadInput, MissingScene) {
  TempDir dir;
  expect_bad_input(dir, dir / "absent.json", {"absent.json", "no such file", "a bundled scene's name"});
}

TEST(BadUsage, UnknownOptionAndBadEpsilon) {
  TempDir dir;
  const auto scene = dir.write("s.json", room_with(kGood));
  EXPECT_EQ(run_certnav({"approx", scene.string(), "--bogus"}).exit_code, 2);
  EXPECT_EQ(run_certnav({"approx", scene.string(), "--epsilon", "-1", "--out", (dir / "o").string()}).exit_code, 2);
  EXPECT_EQ(run_certnav({}).exit_code, 2);
  EXPECT_EQ(run_certnav({"approx", "--help"}).exit_code, 0);
}

}  // namespace
}  // namespace certnav
