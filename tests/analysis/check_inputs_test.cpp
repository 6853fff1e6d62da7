// The inputs room of `certnav check` (analysis/src/check_inputs.hpp), in-process on a genuine run of
// Scene 1: the run passes; an output whose bytes changed without its digest, or a file the run did not
// write, fails manifest.outputs naming the file; a scene file that moved is found under the inputs root
// only with the bytes the manifest recorded (other bytes at the same relative path are not the run's
// scene, and a changed file at the recorded path is a finding, not "not checked"); and a
// scene.resolved.json that is not what the scene file resolves to fails inputs.resolved_scene.
#include "check_inputs.hpp"

#include "certnav/analysis/run_check.hpp"
#include "certnav/analysis/run_record.hpp"
#include "test_utilities/genuine_runs.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <memory>

namespace certnav {
namespace {

// The options of `certnav check --scenes ROOT`.
CheckOptions rooted_at(const std::filesystem::path& root) {
  CheckOptions options;
  options.inputs_root = root;
  return options;
}

namespace fs = std::filesystem;
using test::fails;
using test::verdict_of;
using test::verdicts_text;

class CheckInputs : public ::testing::Test {
 protected:
  // One hybrid run (the paper's EST, so it writes certificates) of a copy of Scene 1 that the tests may
  // move: DIR/inputs/scenes/scene1.json.
  static void SetUpTestSuite() {
    dir_ = std::make_unique<test::TempDir>();
    fs::create_directories(scene_file().parent_path());
    fs::copy_file(test::kScene1, scene_file());
    test::make_run(run_dir(), Method::kHybrid, PlannerChoice::kEst, 1, scene_file().string());
  }
  static void TearDownTestSuite() { dir_.reset(); }

  static fs::path scene_file() { return *dir_ / "inputs/scenes/scene1.json"; }
  static fs::path run_dir() { return *dir_ / "run"; }
  static RunManifest::Input recorded_scene() {
    const InputClaims claims = check_inputs(run_dir(), {});
    for (const RunManifest::Input& in : claims.manifest.value().inputs) {
      if (in.role == "scene") return in;
    }
    ADD_FAILURE() << "the manifest records no scene";
    return {};
  }

  static std::unique_ptr<test::TempDir> dir_;
};
std::unique_ptr<test::TempDir> CheckInputs::dir_;

// Moves a file away for the length of a scope, and back (so the suite's run keeps its scene).
class MovedFile {
 public:
  MovedFile(fs::path from, fs::path to) : from_(std::move(from)), to_(std::move(to)) {
    fs::create_directories(to_.parent_path());
    fs::rename(from_, to_);
  }
  ~MovedFile() { fs::rename(to_, from_); }
  MovedFile(const MovedFile&) = delete;
  MovedFile& operator=(const MovedFile&) = delete;

 private:
  fs::path from_, to_;
};

TEST_F(CheckInputs, AGenuineRunHasEveryOutputAndItsSceneAsTheManifestRecords) {
  const InputClaims claims = check_inputs(run_dir(), {});
  ASSERT_TRUE(claims.manifest.has_value());
  ASSERT_EQ(claims.verdicts.size(), 3U) << verdicts_text(
      claims.verdicts);  // run_directory, manifest.outputs, inputs.scene
  for (const ClaimVerdict& v : claims.verdicts) EXPECT_TRUE(v.holds && v.checked) << verdicts_text(claims.verdicts);
  EXPECT_TRUE(verdict_of(claims.verdicts, "run_directory").holds);
  EXPECT_TRUE(verdict_of(claims.verdicts, "manifest.outputs").holds);
  EXPECT_TRUE(verdict_of(claims.verdicts, "inputs.scene").holds);
  ASSERT_TRUE(claims.scene_file.has_value());
  EXPECT_EQ(fs::path(*claims.scene_file), scene_file());
  EXPECT_TRUE(claims.moved.empty());
  const ClaimVerdict resolved = check_resolved_scene(claims, load_resolved_scene(run_dir()));
  EXPECT_TRUE(resolved.holds && resolved.checked) << resolved.detail;
}

TEST_F(CheckInputs, AnOutputEditedWithoutRehashingFailsTheDigestVerdictNamingTheFile) {
  test::TempDir scratch;
  const fs::path copy = test::copy_run(run_dir(), scratch / "run");
  // The same certificate, written with another indentation: its meaning is intact, its bytes are not.
  const fs::path certificate = copy / run_files::certificate(0);
  const nlohmann::json document = test::read_json(certificate);
  std::ofstream(certificate, std::ios::binary) << document.dump(4) << "\n";
  ASSERT_EQ(test::read_json(certificate), document);

  const InputClaims claims = check_inputs(copy, {});
  const ClaimVerdict outputs = verdict_of(claims.verdicts, "manifest.outputs");
  EXPECT_FALSE(outputs.holds) << outputs.detail;
  EXPECT_TRUE(outputs.checked);
  EXPECT_NE(outputs.detail.find("changed: " + run_files::certificate(0)), std::string::npos) << outputs.detail;
  EXPECT_TRUE(verdict_of(claims.verdicts, "inputs.scene").holds);  // (only the outputs are damaged)
}

TEST_F(CheckInputs, AFileTheRunDidNotWriteFailsTheDigestVerdict) {
  test::TempDir scratch;
  const fs::path copy = test::copy_run(run_dir(), scratch / "run");
  std::ofstream(copy / "certificates/escape-999.json") << "{}\n";
  const ClaimVerdict outputs = verdict_of(check_inputs(copy, {}).verdicts, "manifest.outputs");
  EXPECT_FALSE(outputs.holds);
  EXPECT_NE(outputs.detail.find("certificates/escape-999.json (not the run's)"), std::string::npos) << outputs.detail;
}

TEST_F(CheckInputs, AMovedSceneIsFoundUnderTheInputsRootOnlyWithItsRecordedBytes) {
  const RunManifest::Input recorded = recorded_scene();
  ASSERT_EQ(fs::path(recorded.path), scene_file());
  const fs::path moved_root = *dir_ / "moved";
  const fs::path forged_root = *dir_ / "forged";
  // Another file at the same relative path under another root: Scene 1 with one more byte.
  fs::create_directories(forged_root / "scenes");
  std::ofstream(forged_root / "scenes/scene1.json", std::ios::binary) << test::read_text(scene_file()) << " ";
  const MovedFile away(scene_file(), moved_root / "scenes/scene1.json");

  EXPECT_FALSE(locate_input(recorded, {}).has_value());  // not at its recorded path any more
  const auto found = locate_input(recorded, rooted_at(moved_root));
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(*found, moved_root / "scenes/scene1.json");
  EXPECT_FALSE(locate_input(recorded, rooted_at(forged_root)).has_value());

  // The room records where it found the scene, and re-resolves that file.
  const InputClaims claims = check_inputs(run_dir(), rooted_at(moved_root));
  EXPECT_TRUE(verdict_of(claims.verdicts, "inputs.scene").holds) << verdicts_text(claims.verdicts);
  ASSERT_TRUE(claims.moved.contains(recorded.path));
  EXPECT_EQ(fs::path(claims.moved.at(recorded.path)), moved_root / "scenes/scene1.json");
  ASSERT_TRUE(claims.scene_file.has_value());
  EXPECT_TRUE(check_resolved_scene(claims, load_resolved_scene(run_dir())).holds);
  // Under the forged root the scene is not found: its claim is not checked (which fails), and so is the
  // resolved scene, which needs the scene file.
  const InputClaims forged = check_inputs(run_dir(), rooted_at(forged_root));
  const ClaimVerdict scene = verdict_of(forged.verdicts, "inputs.scene");
  EXPECT_FALSE(scene.holds);
  EXPECT_FALSE(scene.checked) << scene.detail;
  EXPECT_FALSE(forged.scene_file.has_value());
  const ClaimVerdict resolved = check_resolved_scene(forged, load_resolved_scene(run_dir()));
  EXPECT_FALSE(resolved.holds);
  EXPECT_FALSE(resolved.checked);
}

TEST_F(CheckInputs, ASceneFileChangedAtItsRecordedPathIsAFindingNotAnUncheckedClaim) {
  const std::string original = test::read_text(scene_file());
  std::ofstream(scene_file(), std::ios::binary) << original << "\n";
  const InputClaims claims = check_inputs(run_dir(), {});
  std::ofstream(scene_file(), std::ios::binary) << original;  // (the suite's run gets its scene back)
  const ClaimVerdict scene = verdict_of(claims.verdicts, "inputs.scene");
  EXPECT_FALSE(scene.holds);
  EXPECT_TRUE(scene.checked);
  EXPECT_NE(scene.detail.find("changed since the run"), std::string::npos) << scene.detail;
  EXPECT_FALSE(claims.scene_file.has_value());
}

TEST_F(CheckInputs, AResolvedSceneThatIsNotTheReresolvedSceneFileFails) {
  const InputClaims claims = check_inputs(run_dir(), {});
  ASSERT_TRUE(claims.scene_file.has_value());
  test::TempDir scratch;
  const fs::path copy = test::copy_run(run_dir(), scratch / "run");
  const auto edited = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json resolved = test::read_json(run_dir() / run_files::kResolvedScene);  // (one edit at a time)
    edit(resolved);
    test::write_json(copy / run_files::kResolvedScene, resolved);
    return check_resolved_scene(claims, load_resolved_scene(copy));
  };
  const ClaimVerdict goal =
      edited([](nlohmann::json& s) { s["robots"][0]["goal"][0] = s["robots"][0]["goal"][0].get<double>() + 0.1; });
  EXPECT_FALSE(goal.holds);
  EXPECT_TRUE(goal.checked);
  EXPECT_NE(goal.detail.find("'robots' differs"), std::string::npos) << goal.detail;
  const ClaimVerdict tolerance =
      edited([](nlohmann::json& s) { s["parameters"]["executive"]["goal_tolerance_m"] = 0.2; });
  EXPECT_FALSE(tolerance.holds);
  EXPECT_NE(tolerance.detail.find("'parameters' differs"), std::string::npos) << tolerance.detail;
}

}  // namespace
}  // namespace certnav
