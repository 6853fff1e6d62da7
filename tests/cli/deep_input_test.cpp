// No input crashes certnav: documents nested 100 000 levels deep (array and object forms) through every
// command that reads JSON or YAML end with exit 2, a message naming the file and the limit, and
// nothing written — never a signal (the parsers recurse once per level).
#include "test_utilities/run_certnav.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace certnav {
namespace {

namespace fs = std::filesystem;
using test::run_certnav;
using test::TempDir;

std::string deep_array(std::size_t levels) { return std::string(levels, '[') + std::string(levels, ']'); }
std::string deep_object(std::size_t levels) {
  std::string s;
  for (std::size_t k = 0; k < levels; ++k) s += "{\"a\":";
  s += "1";
  s += std::string(levels, '}');
  return s;
}

void expect_refused(const std::vector<std::string>& args, const fs::path& out) {
  const auto r = run_certnav(args);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("nested"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out) && !fs::is_empty(out)) << "something was written to " << out;
}

class DeepInput : public ::testing::TestWithParam<bool> {
 protected:
  [[nodiscard]] std::string document() const { return GetParam() ? deep_array(100'000) : deep_object(100'000); }
};

TEST_P(DeepInput, SceneCommandsRefuseIt) {
  TempDir dir;
  const auto file = dir.write("deep.json", document());
  const auto out = dir.path() / "out";
  expect_refused({"approx", file.string(), "--out", out.string()}, out);
  expect_refused({"simulate", file.string(), "--out", out.string()}, out);
  expect_refused({"scene", "check", file.string(), "--out", out.string()}, out);
  expect_refused({"scene", "sample", file.string(), "--robots", "2", "--seed", "1", "--out", (out / "s.json").string()},
                 out);
  expect_refused({"-q", "bench", "--scene", file.string(), "--seeds", "1", "--out", out.string()}, out);
}

TEST_P(DeepInput, AMapYamlRefusesIt) {
  TempDir dir;
  const auto file = dir.write("deep.yaml", "image: map.pgm\nresolution: 0.05\norigin: " + deep_array(100'000) + "\n");
  const auto out = dir.path() / "out";
  expect_refused({"approx", file.string(), "--out", out.string()}, out);
}

TEST_P(DeepInput, RunDirectoryReadersRefuseIt) {
  TempDir dir;
  const auto run = dir.path() / "run";
  const auto made = run_certnav({"-q", "simulate", std::string(CERTNAV_SCENES_DIR) + "/scene1.json", "--robots", "4",
                                 "--timeout", "5", "--out", run.string()});
  ASSERT_TRUE(made.exit_code == 0 || made.exit_code == 1) << made.output;
  for (const char* file : {"summary.json", "scene.resolved.json", "manifest.json", "events.jsonl"}) {
    TempDir copy;
    const auto damaged = copy.path() / "run";
    fs::copy(run, damaged, fs::copy_options::recursive);
    copy.write(std::string("run/") + file, document() + "\n");
    const auto checked = run_certnav({"check", "--skip-proof", damaged.string()});
    EXPECT_EQ(checked.exit_code, 2) << file << ": " << checked.output;
    EXPECT_NE(checked.output.find("nested"), std::string::npos) << checked.output;
    expect_refused({"-q", "report", damaged.string(), "--out", (copy.path() / "report").string()},
                   copy.path() / "report");
  }
  // A bench directory whose runs.jsonl holds such a line.
  TempDir bench;
  bench.write("b/runs.jsonl", document() + "\n");
  bench.write("b/sweep.json", "{}");
  expect_refused({"-q", "bench", "--merge", (bench.path() / "b").string(), "--out", (bench.path() / "merged").string()},
                 bench.path() / "merged");
}

INSTANTIATE_TEST_SUITE_P(ArraysAndObjects, DeepInput, ::testing::Values(true, false));

}  // namespace
}  // namespace certnav
