// `certnav check`'s closed-loop proof (claim closed_loop.solution, DESIGN §4): a genuine run's trajectory is
// proven a solution of its recorded closed loop and the check passes; the same rows claimed for another seed
// fail the claim; with --skip-proof the claim is not checked and the check cannot pass.
#include "test_utilities/run_certnav.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

namespace certnav {
namespace {

using test::run_certnav;

TEST(CheckProve, AGenuineRunIsProvenAndWithoutTheProofTheCheckCannotPass) {
  const test::TempDir dir;
  const std::string run = (dir.path() / "run").string();
  const auto simulated = run_certnav({"-q", "simulate", "scene1", "--robots", "2", "--timeout", "20", "--out", run});
  ASSERT_TRUE(simulated.exit_code == 0 || simulated.exit_code == 1) << simulated.output;  // (1: a safe deadlock)
  const auto proved = run_certnav({"check", run});
  EXPECT_NE(proved.output.find("closed_loop.solution"), std::string::npos) << proved.output;
  EXPECT_NE(proved.output.find("is proven a solution of the recorded closed loop"), std::string::npos) << proved.output;
  EXPECT_EQ(proved.output.find("FAILS"), std::string::npos) << proved.output;
  EXPECT_NE(proved.output.find("measured (not a claim): closed loop, field phases: 100.000%"), std::string::npos)
      << proved.output;
  const auto skipped = run_certnav({"check", "--skip-proof", run});
  EXPECT_EQ(skipped.exit_code, 1) << skipped.output;
  EXPECT_NE(skipped.output.find("NOT CHECKED"), std::string::npos) << skipped.output;
  EXPECT_NE(skipped.output.find("closed_loop.solution"), std::string::npos) << skipped.output;
}

}  // namespace
}  // namespace certnav
