// `certnav check --prove`: the closed-loop proof's coverage is printed as a measurement, beside the verdicts,
// and changes neither them nor the exit code.
#include "test_utilities/run_certnav.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>

namespace certnav {
namespace {

using test::run_certnav;

TEST(CheckProve, PrintsTheProofsCoverageAndKeepsTheVerdict) {
  const test::TempDir dir;
  const std::string run = (dir.path() / "run").string();
  const auto simulated = run_certnav({"-q", "simulate", "scene1", "--robots", "2", "--timeout", "20", "--out", run});
  ASSERT_TRUE(simulated.exit_code == 0 || simulated.exit_code == 1) << simulated.output;  // (1: a safe deadlock)
  const auto plain = run_certnav({"check", run});
  const auto proved = run_certnav({"check", "--prove", run});
  EXPECT_EQ(proved.exit_code, plain.exit_code) << proved.output;
  EXPECT_NE(proved.output.find("measured (not a claim): closed loop, field phases: "), std::string::npos)
      << proved.output;
  EXPECT_NE(proved.output.find("proven within 0.001 m/s^2 of the seed's disturbance at every instant"),
            std::string::npos);
  EXPECT_EQ(plain.output.find("measured (not a claim)"), std::string::npos) << plain.output;
}

}  // namespace
}  // namespace certnav
