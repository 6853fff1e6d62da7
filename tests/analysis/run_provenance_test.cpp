// Where a run's evidence comes from: a run directory holds the run's own regular files only (no link out of
// it, no FIFO, no certificate named outside certificates/); its scene is the file the reviewer pins, found
// elsewhere only when its recorded path is gone, never inside the run itself; a scene in memory is recorded
// as the copy it is written to; and a goal tolerance that
// would let a robot "arrive" off its goal's disc is refused when the scene is read.
#include "certnav/analysis/run_check.hpp"
#include "certnav/lib/file_digest.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/sim/simulate_run.hpp"
#include "test_utilities/genuine_runs.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>

namespace certnav {
namespace {

namespace fs = std::filesystem;

class RunProvenance : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir;
    fs::copy_file(test::kScene1, dir_->path() / "scene1.json");
    test::make_run(genuine(), Method::kHybrid, PlannerChoice::kEst, 1, (dir_->path() / "scene1.json").string());
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path genuine() { return dir_->path() / "run"; }
  static fs::path scene_copy() { return dir_->path() / "scene1.json"; }
  static fs::path damaged(const std::string& name) { return test::copy_run(genuine(), dir_->path() / name); }
  static test::TempDir* dir_;
};
test::TempDir* RunProvenance::dir_ = nullptr;

TEST_F(RunProvenance, TheGenuineRunPassesAndNamesItsScene) {
  CheckOptions options;
  options.pinned_scene = scene_copy();
  const RunCheckReport report = check_run(genuine(), options);
  EXPECT_TRUE(report.passed()) << test::verdicts_text(report.verdicts);
  EXPECT_FALSE(test::fails(report.verdicts, "inputs.pinned_scene"));
  EXPECT_NE(report.scene.find(*file_sha256(scene_copy())), std::string::npos) << report.scene;
  EXPECT_NE(report.scene.find("every parameter at its default"), std::string::npos) << report.scene;
}

TEST_F(RunProvenance, ASceneOtherThanThePinnedOneFails) {
  test::TempDir other;
  std::ofstream(other.path() / "scene.json") << test::read_json(scene_copy()).dump(1);  // the same scene, other bytes
  CheckOptions options = test::without_proof();
  options.pinned_scene = other.path() / "scene.json";
  EXPECT_TRUE(test::fails(check_run(genuine(), options).verdicts, "inputs.pinned_scene"));
}

TEST_F(RunProvenance, ALinkAFifoOrAForeignFolderInTheRunDirectoryFails) {
  const fs::path linked = damaged("linked");
  fs::remove(linked / "events.jsonl");
  fs::create_symlink(genuine() / "events.jsonl", linked / "events.jsonl");  // the same bytes, through a link
  EXPECT_TRUE(test::fails(check_run(linked, test::without_proof()).verdicts, "run_directory"));
  const fs::path fifo = damaged("fifo");
  ASSERT_EQ(mkfifo((fifo / "certificates" / "escape-999.json").c_str(), 0600), 0);
  test::rehash_outputs(fifo);  // (the forger cannot hash a FIFO: the check must neither hang nor pass)
  EXPECT_TRUE(test::fails(check_run(fifo, test::without_proof()).verdicts, "run_directory"));
  const fs::path folder = damaged("folder");
  fs::create_directories(folder / "extra");
  EXPECT_TRUE(test::fails(check_run(folder, test::without_proof()).verdicts, "run_directory"));
}

TEST_F(RunProvenance, ACertificateNamedOutsideTheRunIsRefusedNamingTheField) {
  for (const std::string name :
       {"/etc/hostname", "certificates/../summary.json", "../run/certificates/escape-000.json"}) {
    const fs::path dir = damaged("named");
    nlohmann::json s = test::read_json(dir / "summary.json");
    s["planner_calls"][0]["certificate"] = name;
    test::write_json(dir / "summary.json", s);
    test::rehash_outputs(dir);
    try {
      (void)check_run(dir, test::without_proof());
      ADD_FAILURE() << name << " was read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("planner_calls[0].certificate"), std::string::npos) << e.what();
    }
    fs::remove_all(dir);
  }
}

TEST_F(RunProvenance, ASceneInsideTheRunDirectoryIsNoInput) {
  const fs::path dir = damaged("self");
  nlohmann::json m = test::read_json(dir / "manifest.json");
  for (nlohmann::json& input : m["inputs"]) {
    if (input["role"] == "scene") {
      input["path"] = (dir / "scene.resolved.json").string();
      input["sha256"] = *file_sha256(dir / "scene.resolved.json");
    }
  }
  test::write_json(dir / "manifest.json", m);
  EXPECT_TRUE(test::fails(check_run(dir, test::without_proof()).verdicts, "inputs.scene"));
}

// --scenes DIR finds a moved input; it does not stand in for an input whose recorded path still exists
// with other bytes (a doctored copy under DIR must not pass for an edited original).
TEST_F(RunProvenance, TheScenesFolderStandsInOnlyForAnInputWhoseRecordedPathIsGone) {
  test::TempDir elsewhere;
  const fs::path copy = elsewhere.path() / scene_copy().filename();
  fs::copy_file(scene_copy(), copy);
  CheckOptions options = test::without_proof();
  options.inputs_root = elsewhere.path();
  const fs::path recorded = scene_copy();
  {
    std::ofstream(recorded, std::ios::app) << "\n";  // the recorded file edited (one byte more)
  }
  EXPECT_TRUE(test::fails(check_run(genuine(), options).verdicts, "inputs.scene"));
  fs::remove(recorded);  // gone: now the copy stands in
  EXPECT_FALSE(test::fails(check_run(genuine(), options).verdicts, "inputs.scene"));
  fs::copy_file(copy, recorded);
  EXPECT_TRUE(check_run(genuine()).passed());
}

// A scene in memory (the Python module's Scene, here cut to three robots) has no file of its own: the run
// writes its copy with its outputs and names it as its scene input, so the run is checked like any other
// and is the run of that file. The copy replaces only the copy of the run it replaces: a foreign file there
// is refused before any work, and a refused request leaves the previous run and its copy whole.
TEST(SceneInMemory, RunsAsItsCopyAndIsCheckedLikeAFile) {
  test::TempDir dir;
  Scene scene = load_scene(test::kScene1);
  keep_first_robots(scene, 3);
  RunRequest request;
  request.scene = (dir.path() / "run.scene.json").string();
  request.scene_value = scene;
  request.method = Method::kHybrid;
  request.out = (dir.path() / "run").string();
  ASSERT_EQ(simulate_run(request).exit_code(), 0);
  const nlohmann::json manifest = test::read_json(dir.path() / "run" / "manifest.json");
  ASSERT_EQ(manifest["inputs"].size(), 1u);
  EXPECT_EQ(manifest["inputs"][0]["path"], request.scene);
  EXPECT_EQ(manifest["inputs"][0]["sha256"], *file_sha256(request.scene));
  EXPECT_EQ(load_scene(request.scene).robots.size(), 3u);
  EXPECT_EQ(manifest["invocation"]["robots"], 0);  // (cut before the run: the copy holds three robots)
  EXPECT_TRUE(check_run(dir.path() / "run").passed());

  RunRequest from_file = request;  // the copy as a scene file: the same run, byte for byte
  from_file.scene_value.reset();
  from_file.out = (dir.path() / "from-file").string();
  ASSERT_EQ(simulate_run(from_file).exit_code(), 0);
  for (const char* name : {"trace.csv.gz", "events.jsonl", "scene.resolved.json"}) {
    EXPECT_EQ(file_sha256(dir.path() / "run" / name), file_sha256(dir.path() / "from-file" / name)) << name;
  }

  const std::string first_copy = *file_sha256(request.scene);
  RunRequest refused = request;
  refused.robots = 4;  // more than the scene in memory holds
  EXPECT_THROW((void)simulate_run(refused), InputError);
  EXPECT_EQ(file_sha256(request.scene), first_copy);
  EXPECT_TRUE(check_run(dir.path() / "run").passed());

  keep_first_robots(request.scene_value.value(), 2);  // the previous run's copy is this run's to replace
  ASSERT_EQ(simulate_run(request).exit_code(), 0);
  EXPECT_EQ(load_scene(request.scene).robots.size(), 2u);
  EXPECT_TRUE(check_run(dir.path() / "run").passed());

  RunRequest foreign = request;
  foreign.scene = (dir.path() / "notes.json").string();
  std::ofstream(foreign.scene) << "{}\n";
  foreign.out = (dir.path() / "other").string();
  try {
    (void)simulate_run(foreign);
    ADD_FAILURE() << "a foreign file at the copy's path was overwritten";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "scene copy") << e.what();
  }
  EXPECT_FALSE(fs::exists(foreign.out));
  EXPECT_EQ(test::read_json(foreign.scene), nlohmann::json::object());
  foreign.scene = (dir.path() / "run" / "scene.json").string();  // inside the run directory
  foreign.out = request.out;
  EXPECT_THROW((void)simulate_run(foreign), InputError);
}

TEST(SceneReading, AGoalToleranceNotBelowARobotsRadiusIsRefused) {
  nlohmann::json scene = test::read_json(test::kScene1);
  scene["parameters"]["executive"]["goal_tolerance_m"] = 0.3;  // Scene 1's robots are 0.3 m
  try {
    (void)scene_from_json(scene, "scene.json");
    ADD_FAILURE() << "a tolerance of a robot's radius was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("parameters.executive.goal_tolerance_m"), std::string::npos) << e.what();
  }
  scene["parameters"]["executive"]["goal_tolerance_m"] = 0.29;
  EXPECT_NO_THROW((void)scene_from_json(scene, "scene.json"));
}

}  // namespace
}  // namespace certnav
