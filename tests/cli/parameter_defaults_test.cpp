// The editions of the parameters' defaults (lib/parameters.hpp): a run records the edition its scene was
// resolved with, `certnav check` re-resolves the scene with it and `--rerun` runs it again with it, so that a
// changed default leaves every recorded run checkable and reproducible; an edition the run did not use, or
// one that does not exist, fails or is refused.
#include "test_utilities/run_certnav.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <string>

namespace certnav {
namespace {

using test::run_certnav;
using test::TempDir;

nlohmann::json read_json(const std::filesystem::path& path) { return nlohmann::json::parse(test::read_text(path)); }
void write_json(const std::filesystem::path& path, const nlohmann::json& j) { std::ofstream(path) << j.dump(2); }

test::RunResult simulate(const std::filesystem::path& out, const std::vector<std::string>& more = {}) {
  std::vector<std::string> args{"-q",       "simulate", "scene1", "--robots",  "2",
                                "--method", "hybrid",   "--out",  out.string()};
  args.insert(args.end(), more.begin(), more.end());
  return run_certnav(args);
}

TEST(ParameterDefaults, ARunRecordsItsEditionAndChecksAndRerunsWithIt) {
  TempDir dir;
  ASSERT_NE(simulate(dir / "new").exit_code, 2);
  ASSERT_NE(simulate(dir / "old", {"--parameter-defaults", "1"}).exit_code, 2);
  EXPECT_EQ(read_json(dir / "new" / "manifest.json")["invocation"]["parameter_defaults"], 3);
  EXPECT_EQ(read_json(dir / "old" / "manifest.json")["invocation"]["parameter_defaults"], 1);
  const nlohmann::json now = read_json(dir / "new" / "scene.resolved.json")["parameters"];
  const nlohmann::json then = read_json(dir / "old" / "scene.resolved.json")["parameters"];
  EXPECT_EQ(now["integrator"]["rtol"], 1e-9);
  EXPECT_EQ(now["field"]["k_goal"], 0.3);
  EXPECT_EQ(now["field"]["goal_speed_m_s"], 0.5);
  EXPECT_EQ(then["integrator"]["rtol"], 1e-8);
  EXPECT_EQ(then["field"]["k_goal"], 0.01);
  EXPECT_FALSE(then["field"].contains("goal_speed_m_s"));  // (none: the paper's quadratic, as runs wrote before)
  for (const char* run : {"new", "old"}) {
    const auto check = run_certnav({"check", "--skip-proof", "--rerun", (dir / run).string()});
    EXPECT_NE(check.output.find("inputs.resolved_scene                    holds"), std::string::npos) << check.output;
    EXPECT_NE(check.output.find("rerun                                    holds"), std::string::npos) << check.output;
  }
  // (the verdict names the parameters against the run's own edition's defaults)
  const auto old = run_certnav({"check", "--skip-proof", (dir / "old").string()});
  EXPECT_NE(old.output.find("(the defaults of edition 1, which the run recorded)"), std::string::npos) << old.output;
}

TEST(ParameterDefaults, AManifestClaimingAnotherEditionFailsTheResolvedScene) {
  TempDir dir;
  ASSERT_NE(simulate(dir / "old", {"--parameter-defaults", "1"}).exit_code, 2);
  // A manifest without the field (as runs before editions wrote) is edition 1: the run still checks.
  nlohmann::json m = read_json(dir / "old" / "manifest.json");
  m["invocation"].erase("parameter_defaults");
  write_json(dir / "old" / "manifest.json", m);
  const auto unnamed = run_certnav({"check", "--skip-proof", (dir / "old").string()});
  EXPECT_TRUE(test::holds_but_the_proof(unnamed)) << unnamed.output;
  // Edition 2 for a run resolved at edition 1: its scene.resolved.json has rtol 1e-8, the scene now resolves
  // to 1e-9.
  m["invocation"]["parameter_defaults"] = 2;
  write_json(dir / "old" / "manifest.json", m);
  const auto claimed = run_certnav({"check", "--skip-proof", (dir / "old").string()});
  EXPECT_EQ(claimed.exit_code, 1) << claimed.output;
  EXPECT_NE(claimed.output.find("inputs.resolved_scene                    FAILS"), std::string::npos) << claimed.output;
  // An edition that does not exist: bad input, naming the field.
  m["invocation"]["parameter_defaults"] = 4;
  write_json(dir / "old" / "manifest.json", m);
  const auto unknown = run_certnav({"check", "--skip-proof", (dir / "old").string()});
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
  EXPECT_NE(unknown.output.find("invocation.parameter_defaults"), std::string::npos) << unknown.output;
}

TEST(ParameterDefaults, SimulateRefusesAnEditionThatDoesNotExist) {
  TempDir dir;
  const auto r = simulate(dir / "run", {"--parameter-defaults", "4"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--parameter-defaults"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "run" / "summary.json"));
}

}  // namespace
}  // namespace certnav
