// `certnav check`'s closed-loop proof (claim closed_loop.solution, DESIGN §4): a genuine run's trajectory is
// proven a solution of its recorded closed loop and the check passes; the same rows claimed for another seed
// fail the claim; with --skip-proof the claim is not checked and the check cannot pass, nor with --proof-from,
// the diagnostic that starts the proof later.
#include "test_utilities/run_certnav.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

namespace certnav {
namespace {

using test::run_certnav;
namespace fs = std::filesystem;

// Each test's own run of Scene 1 with two robots (the edition-2 defaults, 20 s at most).
class CheckProve : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto simulated = run_certnav(
        {"-q", "simulate", "--parameter-defaults", "2", "scene1", "--robots", "2", "--timeout", "20", "--out", run});
    ASSERT_TRUE(simulated.exit_code == 0 || simulated.exit_code == 1) << simulated.output;  // (1: a safe deadlock)
  }

  const test::TempDir dir;
  const std::string run = (dir.path() / "run").string();
};

TEST_F(CheckProve, AGenuineRunIsProvenAndWithoutTheProofTheCheckCannotPass) {
  const auto proved = run_certnav({"check", run});
  EXPECT_NE(proved.output.find("closed_loop.solution"), std::string::npos) << proved.output;
  EXPECT_NE(proved.output.find("is proven a solution of the recorded closed loop"), std::string::npos) << proved.output;
  EXPECT_EQ(proved.output.find("FAILS"), std::string::npos) << proved.output;
  EXPECT_NE(proved.output.find("measured (not a claim): closed loop, field phases: 100.000%"), std::string::npos)
      << proved.output;
  // (the barrier margins on X between the rows: proven with the field phases)
  EXPECT_NE(proved.output.find("at least 1e-12 m^2 on X at every instant of the field phases"), std::string::npos)
      << proved.output;
  const auto skipped = run_certnav({"check", "--skip-proof", run});
  EXPECT_EQ(skipped.exit_code, 1) << skipped.output;
  EXPECT_NE(skipped.output.find("NOT CHECKED"), std::string::npos) << skipped.output;
  EXPECT_NE(skipped.output.find("closed_loop.solution"), std::string::npos) << skipped.output;
  EXPECT_NE(skipped.output.find("on X not proven (check --skip-proof)"), std::string::npos) << skipped.output;
}

// Where the field phases are not proven whole, neither are the barrier margins on X: the rows claimed for
// another seed fail closed_loop.solution, and barrier_margins with it, though every row's margins are positive.
TEST_F(CheckProve, TheBarrierMarginsOnXFailWithTheFieldsProof) {
  // (a proof from a later time, a diagnostic, proves nothing of the barrier margins on X)
  const auto later = run_certnav({"check", "--proof-from", "2", run});
  EXPECT_NE(later.output.find("on X not proven (check --proof-from, a diagnostic)"), std::string::npos) << later.output;
  // Another seed claimed in the summary and the manifest: the disturbance the proof compares with is not the
  // rows', so the field is not proven and the barrier margins on X are not either.
  for (const char* file : {"summary.json", "manifest.json"}) {
    std::ifstream in(fs::path(run) / file);
    nlohmann::json j = nlohmann::json::parse(in);
    if (j.contains("seed")) j["seed"] = 2;
    if (j.contains("invocation")) j["invocation"]["seed"] = 2;
    std::ofstream(fs::path(run) / file) << j.dump(2);
  }
  const auto swapped = run_certnav({"check", run});
  EXPECT_EQ(swapped.exit_code, 1) << swapped.output;
  EXPECT_NE(swapped.output.find("on X not proven (closed_loop.solution does not hold over the whole field phases)"),
            std::string::npos)
      << swapped.output;
}

// `--proof-from T` starts the proof at the first knot at or after T: it proves less of the trajectory, says so,
// and leaves the claim not checked, so that a diagnostic run of the proof is never a pass.
TEST_F(CheckProve, AProofFromALaterTimeIsADiagnosticThatCannotPass) {
  const auto whole = run_certnav({"check", run});
  const auto later = run_certnav({"check", "--proof-from", "2", run});
  EXPECT_EQ(later.exit_code, 1) << later.output;
  EXPECT_NE(later.output.find("closed_loop.solution                     NOT CHECKED  from t = 2 s only"),
            std::string::npos)
      << later.output;
  EXPECT_NE(later.output.find("check: FAILED: 0 claims fail, 1 not checked"), std::string::npos) << later.output;
  // (the field time it proved: the run's after t = 2 s only, from the first knot there, 0.05 s apart at most
  // where the rows allow)
  const auto proven_span = [](const std::string& out) {
    const std::string key = "closed loop, field phases: 100.000% of ";
    const auto at = out.find(key);
    return at == std::string::npos ? -1.0 : std::stod(out.substr(at + key.size()));
  };
  ASSERT_GT(proven_span(whole.output), 3.0) << whole.output;
  EXPECT_NEAR(proven_span(later.output), proven_span(whole.output) - 2.0, 0.1) << later.output;
  const auto both = run_certnav({"check", "--proof-from", "2", "--skip-proof", run});
  EXPECT_EQ(both.exit_code, 2) << both.output;
}

}  // namespace
}  // namespace certnav
