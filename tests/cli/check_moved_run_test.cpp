// A run directory checked where it was not written: its inputs moved with it (a clone elsewhere, a
// published sample). check finds them with --scenes DIR only when their bytes are the recorded ones,
// and check --rerun regenerates a trace the directory left out, against the manifest's SHA-256.
#include "test_utilities/run_certnav.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace certnav {
namespace {

namespace fs = std::filesystem;
using test::run_certnav;
using test::TempDir;

// A copy of the bundled Building 31 scene and its map, in `root`/scenes.
fs::path copy_building31(const fs::path& root) {
  const fs::path from(CERTNAV_SCENES_DIR);
  fs::create_directories(root / "scenes" / "maps");
  fs::copy_file(from / "mit-building31.json", root / "scenes" / "mit-building31.json");
  fs::copy(from / "maps" / "mit-building31", root / "scenes" / "maps" / "mit-building31", fs::copy_options::recursive);
  return root / "scenes" / "mit-building31.json";
}

class MovedRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const fs::path scene = copy_building31(dir_->path() / "written-here");
    const auto r = run_certnav({"-q", "simulate", scene.string(), "--robots", "5", "--method", "hybrid", "--out",
                                (dir_->path() / "written-here" / "run").string()});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    fs::rename(dir_->path() / "written-here", dir_->path() / "moved");
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path moved() { return dir_->path() / "moved"; }
  static TempDir* dir_;
};
TempDir* MovedRun::dir_ = nullptr;

TEST_F(MovedRun, WithoutItsInputsNothingThatNeedsThemHolds) {
  const auto r = run_certnav({"check", "--skip-proof", (moved() / "run").string()});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("not found"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("every claim holds"), std::string::npos) << r.output;
}

TEST_F(MovedRun, ScenesDirFindsTheInputsByTheirBytes) {
  const auto r = run_certnav({"check", (moved() / "run").string(), "--scenes", (moved() / "scenes").string()});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("recorded at"), std::string::npos) << r.output;
}

TEST_F(MovedRun, ScenesDirWithAnEditedMapIsNotTheRunsMap) {
  TempDir other;
  const fs::path scene = copy_building31(other.path());
  for (const auto& entry : fs::directory_iterator(other.path() / "scenes" / "maps" / "mit-building31")) {
    if (entry.path().extension() == ".yaml") std::ofstream(entry.path(), std::ios::app) << "# edited\n";
  }
  const auto r = run_certnav(
      {"check", "--skip-proof", (moved() / "run").string(), "--scenes", (other.path() / "scenes").string()});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("inputs.map_yaml"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("every claim holds"), std::string::npos) << r.output;
}

TEST_F(MovedRun, ATraceLeftOutIsNotCheckedUntilRerunRegeneratesItByItsDigest) {
  TempDir copy;
  fs::copy(moved() / "run", copy / "run", fs::copy_options::recursive);
  fs::remove(copy / "run" / "trace.csv.gz");
  const auto without = run_certnav({"check", (copy / "run").string(), "--scenes", (moved() / "scenes").string()});
  EXPECT_EQ(without.exit_code, 1) << without.output;
  EXPECT_NE(without.output.find("NOT CHECKED"), std::string::npos) << without.output;
  EXPECT_NE(without.output.find("absent: trace.csv.gz"), std::string::npos) << without.output;
  const auto rerun =
      run_certnav({"check", (copy / "run").string(), "--scenes", (moved() / "scenes").string(), "--rerun"});
  EXPECT_EQ(rerun.exit_code, 0) << rerun.output;
  EXPECT_NE(rerun.output.find("regenerated with the manifest's SHA-256"), std::string::npos) << rerun.output;
  EXPECT_NE(rerun.output.find("closed_loop.solution"), std::string::npos)
      << rerun.output;                                      // the trace was checked whole
  EXPECT_FALSE(fs::exists(copy / "run" / "trace.csv.gz"));  // (the directory is left as it was)
}

}  // namespace
}  // namespace certnav
