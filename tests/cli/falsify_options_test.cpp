// End-to-end tests of `certnav falsify`'s further search spaces and its controller stress mode: a law whose
// funnel is wider than the certified tube (must find the funnel violation, sooner than random search, and
// the certified law must not show one), plant gain mismatch (labelled, and the Lyapunov violation it causes
// recomputed by `certnav check`), and starts moved inside discs that keep every start condition.
#include "test_utilities/falsify_runs.hpp"
#include "test_utilities/run_certnav.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace certnav::test {
namespace {

namespace fs = std::filesystem;

TEST(FalsifyStressFunnel, FindsTheRobotLeavingTheCertifiedTubeSoonerThanRandomSearch) {
  // Scene 1's escapes (its first 4 robots, who escape together) with the law tracking in a funnel 80 × the
  // certified one: constant pushes near full strength (still admissible) carry an escaping robot out of the
  // certified ρ, which the funnel monitor keeps; random inputs seldom push that hard that long (at 90 × the
  // 12 robots' joint escape leaves the funnel under any input: no search needed)
  TempDir dir;
  const std::vector<std::string> args{"--robots",        "4",  "--method",    "hybrid", "--objective",   "funnel",
                                      "--stress-funnel", "80", "--harmonics", "0",      "--budget-runs", "20",
                                      "--seed",          "1"};
  const RunResult r = falsify(dir.path() / "f", args);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("STRESS (the law's funnel 80 x the certified one): violation found"), std::string::npos)
      << r.output;
  const nlohmann::json s = read_json(dir.path() / "f" / "falsify.json");
  EXPECT_EQ(s.at("mode"), "stress");
  EXPECT_EQ(s.at("stress").at("funnel_factor").get<double>(), 80.0);
  EXPECT_EQ(s.at("stress").at("lambda_factor").get<double>(), 1.0);  // the inputs stay admissible
  const nlohmann::json worst = read_json(dir.path() / "f" / "worst" / "summary.json");
  EXPECT_GT(worst.at("funnel_violations").get<long>(), 0);
  EXPECT_EQ(worst.at("disturbance_violations").get<long>(), 0);
  EXPECT_EQ(worst.at("parameters").at("ppc").at("stress_funnel_factor").get<double>(), 80.0);
  // check replays the wide law and the certified monitor from the recorded scene: the violation recomputed
  const RunResult check = run_certnav({"check", (dir.path() / "f" / "worst").string()});
  EXPECT_EQ(check.exit_code, 1) << check.output;
  EXPECT_NE(check.output.find("claimed 1, 1 in events.jsonl, 1 recomputed"), std::string::npos) << check.output;
  EXPECT_NE(check.output.find("0 not checked"), std::string::npos) << check.output;

  std::vector<std::string> random = args;
  random.insert(random.end(), {"--search", "random"});
  falsify(dir.path() / "r", random);
  EXPECT_LT(runs_to_violation(dir.path() / "f"), runs_to_violation(dir.path() / "r"));

  // the certified law under the same search: no funnel violation, and no STRESS label
  std::vector<std::string> certified{"--method",    "hybrid", "--objective",   "funnel",
                                     "--harmonics", "0",      "--budget-runs", "8"};
  const RunResult ok = falsify(dir.path() / "c", certified);
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_EQ(ok.output.find("STRESS"), std::string::npos) << ok.output;
  EXPECT_FALSE(read_json(dir.path() / "c" / "worst" / "summary.json")
                   .at("parameters")
                   .at("ppc")
                   .contains("stress_funnel_factor"));
}

TEST(FalsifyStressFunnel, IsRefusedWithoutEscapesOrBelowOne) {
  TempDir dir;
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--method", "field", "--stress-funnel", "10"},
        std::vector<std::string>{"--method", "hybrid", "--stress-funnel", "0.5"}}) {
    const RunResult r = falsify(dir.path() / "x", args);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("--stress-funnel"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir.path() / "x" / "falsify.json"));
  }
}

TEST(FalsifyGainMismatch, IsLabelledAndTheLyapunovViolationItCausesIsRecomputed) {
  TempDir dir;
  const RunResult r =
      falsify(dir.path() / "f", {"--robots", "4", "--method", "field", "--objective", "lyapunov", "--gain-mismatch",
                                 "0.5", "--harmonics", "0", "--budget-runs", "4", "--timeout", "60"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("with plant gains within 1 +- 0.5 (outside the paper's model): violation found"),
            std::string::npos)
      << r.output;
  const nlohmann::json s = read_json(dir.path() / "f" / "falsify.json");
  EXPECT_EQ(s.at("space").at("gain_mismatch").get<double>(), 0.5);
  EXPECT_EQ(s.at("space").at("dimension").get<std::size_t>(), 4U * 3U);
  for (std::size_t k = 0; k < s.at("runs").get<std::size_t>(); ++k) {
    const nlohmann::json scene = read_json(dir.path() / "f" / "scenes" / ("run-000" + std::to_string(k) + ".json"));
    const auto gains = scene.at("parameters").at("plant").at("input_gain").get<std::vector<double>>();
    ASSERT_EQ(gains.size(), 4U);
    for (double g : gains) {
      EXPECT_GE(g, 0.5);
      EXPECT_LE(g, 1.5);
    }
  }
  const RunResult check = run_certnav({"check", (dir.path() / "f" / "worst").string()});
  EXPECT_EQ(check.exit_code, 1) << check.output;
  EXPECT_NE(check.output.find("summary.lyapunov_violations"), std::string::npos) << check.output;
  EXPECT_NE(check.output.find("0 not checked"), std::string::npos) << check.output;
  EXPECT_EQ(falsify(dir.path() / "x", {"--gain-mismatch", "1"}).exit_code, 2);  // a gain of 0 would cut the input
}

TEST(FalsifyStartPerturbation, MovesTheStartsWithinTheirDiscsAndRefusesARadiusThatBreaksOne) {
  TempDir dir;
  const RunResult r = falsify(dir.path() / "f", {"--robots", "2", "--method", "field", "--start-perturbation", "0.3",
                                                 "--harmonics", "0", "--budget-runs", "4", "--timeout", "30"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json base = read_json(kFalsifyScene);
  double farthest = 0.0;
  for (std::size_t k = 0; k < 4; ++k) {
    const nlohmann::json scene = read_json(dir.path() / "f" / "scenes" / ("run-000" + std::to_string(k) + ".json"));
    for (std::size_t i = 0; i < 2; ++i) {
      const auto a = base.at("robots").at(i).at("start").get<std::vector<double>>();
      const auto b = scene.at("robots").at(i).at("start").get<std::vector<double>>();
      const double moved = std::hypot(b[0] - a[0], b[1] - a[1]);
      EXPECT_LE(moved, 0.3 + 1e-12);
      farthest = std::max(farthest, moved);
    }
  }
  EXPECT_NEAR(farthest, 0.3, 1e-12);  // the extremal exploration puts starts on their discs' rims
  const RunResult check = run_certnav({"check", (dir.path() / "f" / "worst").string()});
  EXPECT_NE(check.output.find("every claim holds"), std::string::npos) << check.output;

  const RunResult bad = falsify(dir.path() / "b", {"--robots", "2", "--method", "field", "--start-perturbation", "3"});
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--start-perturbation"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("robot 0"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir.path() / "b" / "falsify.json"));
}

}  // namespace
}  // namespace certnav::test
