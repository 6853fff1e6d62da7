// What a mistyped command line gets: a misspelt command or option names the nearest one (exit 2, with
// certnav's "error:" prefix, CLI11's own errors too), and every command that reads a scene takes the same
// argument — a path first, then a bundled scene's name — naming the bundled scenes when neither fits.
#include "test_utilities/run_certnav.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace certnav {
namespace {

using test::run_certnav;

bool has(const test::RunResult& r, const std::string& text) { return r.output.find(text) != std::string::npos; }

TEST(CommandLine, AMisspeltCommandNamesTheNearestOne) {
  for (const std::vector<std::string>& args : {std::vector<std::string>{"simulat", "x"}, {"help", "simulat"}}) {
    const auto r = run_certnav(args);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_TRUE(has(r, "certnav: error: unknown command 'simulat'; did you mean 'simulate'?")) << r.output;
  }
  const auto far = run_certnav({"zzzzzz"});
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_TRUE(has(far, "unknown command 'zzzzzz'")) << far.output;
  EXPECT_FALSE(has(far, "did you mean")) << far.output;  // nothing is near it
  const auto help = run_certnav({"help", "simulate"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_TRUE(has(help, "Usage: certnav simulate")) << help.output;
}

TEST(CommandLine, AMisspeltOptionNamesTheNearestOneWithThePrefix) {
  const auto r = run_certnav({"simulate", "scene1", "--timeout_sec", "3"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(has(r, "certnav: error: ")) << r.output;
  EXPECT_TRUE(has(r, "--timeout_sec is not an option of simulate; did you mean --timeout?")) << r.output;
  const auto seeds = run_certnav({"bench", "--seedz", "3"});
  EXPECT_EQ(seeds.exit_code, 2);
  EXPECT_TRUE(has(seeds, "did you mean --seeds?")) << seeds.output;
  const auto none = run_certnav({"simulate"});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_TRUE(has(none, "certnav: error: ")) << none.output;
}

TEST(CommandLine, EveryCommandTakesABundledSceneByNameOrByItsSourceTreePath) {
  test::TempDir dir;
  const auto check = run_certnav({"scene", "check", "scene1"});
  EXPECT_EQ(check.exit_code, 0) << check.output;
  EXPECT_TRUE(has(check, "valid; 12 robots")) << check.output;
  // "scenes/scene1.json" where there is no such file (the tests run outside the source tree's root): the
  // bundled scene, and a line that says so.
  ASSERT_FALSE(std::filesystem::exists("scenes/scene1.json"));
  const auto by_path = run_certnav({"scene", "check", "scenes/scene1.json"});
  EXPECT_EQ(by_path.exit_code, 0) << by_path.output;
  EXPECT_TRUE(has(by_path, "no such file; using the bundled scene 'scene1'")) << by_path.output;
  const auto run =
      run_certnav({"simulate", "scene1", "--robots", "2", "--timeout", "2", "--out", (dir / "r").string()});
  EXPECT_EQ(run.exit_code, 1) << run.output;  // (a timeout: the run ran)
  EXPECT_TRUE(std::filesystem::exists(dir / "r" / "summary.json"));
  const auto approx = run_certnav({"approx", "scene1", "--out", (dir / "a").string()});
  EXPECT_EQ(approx.exit_code, 0) << approx.output;
  const auto missing = run_certnav({"simulate", "no-such-scene", "--out", (dir / "m").string()});
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_TRUE(has(missing, "no-such-scene: (file): expected a scene .json file or a bundled scene's name ("))
      << missing.output;
  EXPECT_TRUE(has(missing, "willow-garage")) << missing.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "m"));
}

TEST(CommandLine, CheckOfAFalsifyOrBenchFolderPointsToItsRuns) {
  test::TempDir dir;
  dir.write("f/falsify.json", "{}\n");
  const auto falsify = run_certnav({"check", (dir / "f").string()});
  EXPECT_EQ(falsify.exit_code, 2) << falsify.output;
  EXPECT_TRUE(has(falsify, "certnav falsify's output: check its worst case")) << falsify.output;
  EXPECT_TRUE(has(falsify, (dir / "f" / "worst").string())) << falsify.output;
  dir.write("b/sweep.json", "{}\n");
  const auto bench = run_certnav({"check", (dir / "b").string()});
  EXPECT_EQ(bench.exit_code, 2) << bench.output;
  EXPECT_TRUE(has(bench, "certnav bench's output: its runs are the directories under")) << bench.output;
}

TEST(CommandLine, SceneSampleOfAMapYamlSaysWhatItNeeds) {
  test::TempDir dir;
  const auto yaml = dir.write("map.yaml", "image: map.png\nresolution: 0.05\norigin: [0, 0, 0]\n");
  const auto r = run_certnav({"scene", "sample", yaml.string()});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(has(r, "expected a scene .json: scene sample adds robots to a scene")) << r.output;
  EXPECT_FALSE(has(r, "json.exception")) << r.output;
}

// The lines of `output` that say Scene 1's free space reaches the workspace's edge.
std::vector<std::string> open_edge_lines(const std::string& output) {
  std::vector<std::string> lines;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) {
    if (line.find("free space reaches the workspace's edge") != std::string::npos) lines.push_back(line);
  }
  return lines;
}

TEST(CommandLine, ScenesOneOpenEdgeIsOneWarningLineOncePerCommand) {
  test::TempDir dir;
  const std::string out = (dir / "out").string();
  const std::vector<std::vector<std::string>> commands{
      {"scene", "check", "scene1"},
      {"scene", "sample", "scene1", "--robots", "13", "--out", (dir / "sampled.json").string()},
      {"approx", "scene1", "--out", (dir / "approx").string()},
      {"simulate", "scene1", "--robots", "2", "--method", "field", "--timeout", "2", "--out", (dir / "run").string()},
      // (the runs of bench and falsify are child processes: the command itself says it, once)
      {"bench", "--scene", "scene1", "--robots", "2", "--seeds", "2", "--method", "field", "--jobs", "1", "--out",
       (dir / "bench").string()},
      {"falsify", "scene1", "--robots", "2", "--method", "field", "--budget-runs", "2", "--jobs", "1", "--timeout", "2",
       "--out", (dir / "falsify").string()}};
  for (std::vector<std::string> args : commands) {
    args.insert(args.begin(), "-q");  // (a warning is no progress line: --quiet keeps it)
    const auto r = run_certnav(args);
    EXPECT_LE(r.exit_code, 1) << args[1] << ": " << r.output;
    const std::vector<std::string> lines = open_edge_lines(r.output);
    ASSERT_EQ(lines.size(), 1U) << args[1] << ": " << r.output;
    EXPECT_EQ(lines[0].rfind("certnav: warning: ", 0), 0U) << lines[0];
    EXPECT_TRUE(has(r, "\"workspace\": {\"walls\": true} makes the edges walls)\n")) << r.output;
  }
  // Reading a run again (check, report) says nothing of it: the run's command said it.
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"check", (dir / "run").string()}, {"report", (dir / "run").string(), "--out", (dir / "report").string()}}) {
    EXPECT_TRUE(open_edge_lines(run_certnav(args).output).empty()) << args[0];
  }
}

}  // namespace
}  // namespace certnav
