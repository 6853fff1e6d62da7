// A JSON document saying one key twice is refused by every command that reads it — a scene, each file of
// a run directory, a bench's runs.jsonl, an approx.json — with exit 2, the file and the key's path named
// and nothing written, instead of the last one silently winning.
#include "test_utilities/run_certnav.hpp"
#include "test_utilities/temp_dir.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace certnav {
namespace {

namespace fs = std::filesystem;
using test::read_text;
using test::run_certnav;
using test::TempDir;

// `text` (a JSON object) with `key` said again, first, with the value it has (the same value: even that
// is refused, since a reader cannot know which one was meant).
std::string with_key_twice(const std::string& text, const std::string& key) {
  const nlohmann::json document = nlohmann::json::parse(text);
  const std::size_t brace = text.find('{');
  return text.substr(0, brace + 1) + nlohmann::json(key).dump() + ": " + document.at(key).dump() + ", " +
         text.substr(brace + 1);
}

void expect_refused(const std::vector<std::string>& args, const fs::path& out, const std::string& file,
                    const std::string& path) {
  const auto r = run_certnav(args);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  const std::string needle = file + ": " + path + ": expected each key once in its object";
  EXPECT_NE(r.output.find(needle), std::string::npos) << "missing '" << needle << "' in: " << r.output;
  EXPECT_FALSE(fs::exists(out) && !fs::is_empty(out)) << "something was written to " << out;
}

constexpr const char* kRoom = R"({"name": "b", "workspace": {"min": [0, 0], "max": [10, 10]},
  "robots": [{"radius_m": 0.3, "start": [1, 1], "goal": [9, 9], "label": "first"},
             {"radius_m": 0.3, "start": [1, 9], "goal": [9, 1], LABEL}]})";

std::string room(const std::string& label) {
  std::string text = kRoom;
  return text.replace(text.find("LABEL"), 5, label);
}

TEST(DuplicateKey, SceneCommandsRefuseIt) {
  TempDir dir;
  EXPECT_EQ(run_certnav({"scene", "check", dir.write("ok.json", room(R"("label": "x")")).string()}).exit_code, 0);
  for (const auto& [text, path] :
       std::vector<std::pair<std::string, std::string>>{{with_key_twice(room(R"("label": "x")"), "name"), "name"},
                                                        {room(R"("label": "x", "label": "y")"), "robots[1].label"}}) {
    const auto file = dir.write("s.json", text);
    const auto out = dir.path() / "out";
    expect_refused({"approx", file.string(), "--out", out.string()}, out, "s.json", path);
    expect_refused({"simulate", file.string(), "--out", out.string()}, out, "s.json", path);
    expect_refused({"scene", "check", file.string(), "--out", out.string()}, out, "s.json", path);
    expect_refused(
        {"scene", "sample", file.string(), "--robots", "2", "--seed", "1", "--out", (out / "s.json").string()}, out,
        "s.json", path);
    expect_refused({"-q", "bench", "--scene", file.string(), "--seeds", "1", "--out", out.string()}, out, "s.json",
                   path);
  }
}

TEST(DuplicateKey, RunDirectoryReadersRefuseIt) {
  TempDir dir;
  const auto run = dir.path() / "run";
  const auto made = run_certnav({"-q", "simulate", std::string(CERTNAV_SCENES_DIR) + "/scene1.json", "--robots", "4",
                                 "--method", "hybrid", "--out", run.string()});
  ASSERT_EQ(made.exit_code, 0) << made.output;
  ASSERT_TRUE(fs::exists(run / "certificates/escape-000.json"));
  for (const auto& [file, key] :
       std::vector<std::pair<std::string, std::string>>{{"summary.json", "status"},
                                                        {"manifest.json", "outputs"},
                                                        {"scene.resolved.json", "name"},
                                                        {"events.jsonl", "type"},
                                                        {"certificates/escape-000.json", "verdict"}}) {
    TempDir copy;
    const auto damaged = copy.path() / "run";
    fs::copy(run, damaged, fs::copy_options::recursive);
    std::string text = read_text(damaged / file);
    if (file == "events.jsonl") {
      const std::size_t end = text.find('\n');
      text = with_key_twice(text.substr(0, end), key) + text.substr(end);
    } else {
      text = with_key_twice(text, key);
    }
    copy.write("run/" + file, text);
    const std::string where = file == "events.jsonl" ? file + ":1" : file;
    const auto checked = run_certnav({"check", "--skip-proof", damaged.string()});
    EXPECT_EQ(checked.exit_code, 2) << file << ": " << checked.output;
    EXPECT_NE(checked.output.find(where + ": " + key + ": expected each key once"), std::string::npos)
        << checked.output;
    expect_refused({"-q", "report", damaged.string(), "--out", (copy.path() / "report").string()},
                   copy.path() / "report", where, key);
  }
}

TEST(DuplicateKey, BenchAndApproxOutputsRefuseIt) {
  TempDir dir;
  const auto approx = dir.path() / "approx";
  ASSERT_EQ(
      run_certnav({"-q", "approx", dir.write("ok.json", room(R"("label": "x")")).string(), "--out", approx.string()})
          .exit_code,
      0);
  dir.write("approx/approx.json", with_key_twice(read_text(approx / "approx.json"), "epsilon_m"));
  expect_refused({"-q", "report", approx.string(), "--out", (dir / "report").string()}, dir / "report", "approx.json",
                 "epsilon_m");
  // A bench directory whose runs.jsonl says a run's status twice.
  dir.write("b/runs.jsonl", R"({"scene": "scene1", "status": "success", "status": "timeout"})"
                            "\n");
  dir.write("b/sweep.json", "{}");
  expect_refused({"-q", "bench", "--merge", (dir / "b").string(), "--out", (dir / "merged").string()}, dir / "merged",
                 "runs.jsonl:1", "status");
}

}  // namespace
}  // namespace certnav
