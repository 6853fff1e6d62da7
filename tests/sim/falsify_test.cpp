// The falsification search (sim/falsify.hpp) on synthetic margins, its search space and the harmonic
// disturbance it writes into scenes.
#include "certnav/sim/falsify.hpp"
#include "certnav/lib/disturbance.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"
#include "certnav/lib/parameters.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

namespace certnav {
namespace {

// A margin with a small violating ball around z* (radius 0.25 in [−1, 1]^P), smooth outside it.
MarginReading ball_margin(const std::vector<double>& z, double centre) {
  double d2 = 0.0;
  for (double v : z) d2 += (v - centre) * (v - centre);
  MarginReading r;
  r.margin = std::sqrt(d2) - 0.25;
  r.violation = r.margin < 0.0;
  r.status = "success";
  return r;
}

BatchEvaluator counting(std::size_t& calls, double centre) {
  return [&calls, centre](const std::vector<std::vector<double>>& points) {
    std::vector<MarginReading> out;
    for (const auto& z : points) {
      ++calls;
      out.push_back(ball_margin(z, centre));
    }
    return out;
  };
}

TEST(FalsifySearch, HonoursTheBudgetExactlyCountingEveryDifference) {
  for (std::size_t budget : {1U, 5U, 17U, 40U}) {
    std::size_t calls = 0;
    FalsifySearchOptions o;
    o.budget = budget;
    const FalsifySearchResult r = falsify_search(6, o, counting(calls, 5.0));  // unreachable ball: no violation
    EXPECT_EQ(calls, r.history.size());
    EXPECT_EQ(r.history.size(), budget);  // every run used, none beyond
    EXPECT_FALSE(r.first_violation.has_value());
  }
}

TEST(FalsifySearch, RefinementFindsASmallViolatingRegionThatExplorationMisses) {
  // the ball around (0.6, …, 0.6) in 6 dimensions is ~1e-4 of the box: 40 random points miss it, the
  // descent from the best explored point reaches it
  std::size_t calls = 0;
  FalsifySearchOptions o;
  o.budget = 40;
  const FalsifySearchResult r = falsify_search(6, o, counting(calls, 0.6));
  ASSERT_TRUE(r.first_violation.has_value());
  EXPECT_LT(r.history[r.worst].reading.margin, 0.0);
  EXPECT_EQ(r.history.size(), calls);
  bool refined = false;
  for (const SearchPoint& p : r.history) refined = refined || p.phase == SearchPhase::kGradient;
  EXPECT_TRUE(refined);
  std::size_t random_calls = 0;
  o.random_only = true;
  EXPECT_FALSE(falsify_search(6, o, counting(random_calls, 0.6)).first_violation.has_value());
}

// A violation only where every block of 2 coordinates is saturated (largest |z| >= 0.95), as a push must be
// at full strength to run a robot away: ~1e-4 of the box for 4 blocks.
MarginReading saturated_margin(const std::vector<double>& z) {
  double weakest = 1e9;
  for (std::size_t b = 0; b < z.size(); b += 2)
    weakest = std::min(weakest, std::max(std::abs(z[b]), std::abs(z[b + 1])));
  MarginReading r;
  r.margin = 0.95 - weakest;
  r.violation = r.margin < 0.0;
  return r;
}

TEST(FalsifySearch, ExplorationPutsEveryOtherPointOnTheSurfaceOfEachBlock) {
  FalsifySearchOptions o;
  o.budget = 10;
  o.exploration_fraction = 1.0;
  o.blocks.assign(2, {6, 3.0});  // H = 1: scaled to largest |coordinate| 1 + 2H = 3
  const FalsifySearchResult r = falsify_search(12, o, [](const std::vector<std::vector<double>>& points) {
    return std::vector<MarginReading>(points.size(), MarginReading{1.0, false, true, "success"});
  });
  ASSERT_EQ(r.history.size(), 10U);
  for (std::size_t k = 0; k < r.history.size(); ++k) {
    for (std::size_t b = 0; b < 12; b += 6) {
      double largest = 0.0;
      for (std::size_t j = b; j < b + 6; ++j) largest = std::max(largest, std::abs(r.history[k].z[j]));
      if (k % 2 == 0) {
        EXPECT_NEAR(largest, 3.0, 1e-12) << "point " << k;
      } else {
        EXPECT_LE(largest, 1.0) << "point " << k;  // the Latin hypercube's own point, inside the box
      }
    }
  }
}

TEST(FalsifySearch, ExtremalExplorationFindsWhatOnlySaturatedInputsViolate) {
  const BatchEvaluator evaluate = [](const std::vector<std::vector<double>>& points) {
    std::vector<MarginReading> out;
    for (const auto& z : points) out.push_back(saturated_margin(z));
    return out;
  };
  FalsifySearchOptions o;
  o.budget = 20;
  o.blocks.assign(4, {2, 1.0});
  const FalsifySearchResult found = falsify_search(8, o, evaluate);
  ASSERT_TRUE(found.first_violation.has_value());
  EXPECT_EQ(*found.first_violation, 0U);  // the first explored point is on every block's surface
  o.random_only = true;
  EXPECT_FALSE(falsify_search(8, o, evaluate).first_violation.has_value());
  o.random_only = false;
  o.extremal_exploration = false;  // without it the search is as blind as random here
  EXPECT_FALSE(falsify_search(8, o, evaluate).first_violation.has_value());
}

TEST(FalsifySearch, StopsAfterTheBatchOfTheFirstViolation) {
  std::size_t calls = 0;
  FalsifySearchOptions o;
  o.budget = 30;
  const FalsifySearchResult r = falsify_search(2, o, [&](const std::vector<std::vector<double>>& points) {
    std::vector<MarginReading> out;
    for (std::size_t k = 0; k < points.size(); ++k, ++calls) {
      MarginReading m;
      m.margin = calls == 1 ? -1.0 : 1.0;
      m.violation = m.margin < 0.0;
      out.push_back(m);
    }
    return out;
  });
  ASSERT_TRUE(r.first_violation.has_value());
  EXPECT_EQ(*r.first_violation, 1U);
  EXPECT_EQ(r.worst, 1U);
  EXPECT_EQ(r.history.size(), o.batch);  // the rest of its batch, nothing after
}

TEST(FalsifySearch, TheSameSeedGivesTheSameSearchAndAnotherSeedAnother) {
  const auto points = [](std::uint64_t seed) {
    std::size_t calls = 0;
    FalsifySearchOptions o;
    o.budget = 25;
    o.seed = seed;
    std::vector<std::vector<double>> zs;
    for (const SearchPoint& p : falsify_search(4, o, counting(calls, 5.0)).history) zs.push_back(p.z);
    return zs;
  };
  EXPECT_EQ(points(3), points(3));
  EXPECT_NE(points(3), points(4));
}

TEST(FalsifySearch, RefusesAnEmptyBudget) {
  std::size_t calls = 0;
  FalsifySearchOptions o;
  o.budget = 0;
  EXPECT_THROW(falsify_search(2, o, counting(calls, 0.0)), InputError);
}

TEST(HarmonicDisturbance, StaysWithinAmplitudeTimesSpeedWhateverTheCoefficients) {
  FalsifySpace space;
  space.robots = 3;
  space.harmonics = 2;
  space.amplitude = 0.7;
  std::mt19937_64 engine(7);
  std::uniform_real_distribution<double> u(-40.0, 40.0);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> z(space.dimension());
    for (double& v : z) v = u(engine);  // far outside the exploration box: saturation must hold anyway
    const Disturbance d(space.disturbance(z, DisturbanceParameters{}), space.robots, 1);
    for (std::size_t i = 0; i < space.robots; ++i) {
      for (double t = 0.0; t < 20.0; t += 0.37) {
        const Vec2 v(u(engine) / 10.0, u(engine) / 10.0);
        EXPECT_LE(d.force(i, t, v).norm(), 0.7 * v.norm() * (1.0 + 1e-15));
        EXPECT_EQ(d.force(i, t, Vec2::Zero()).norm(), 0.0);  // f(x, 0, t) = 0
      }
    }
  }
}

TEST(HarmonicDisturbance, IsTheHarmonicSumBelowTheSaturation) {
  DisturbanceParameters p;
  p.model = "harmonic";
  p.amplitude_max = 10.0;
  p.harmonics = {{{0.0, 0.1, -0.2, 0.0, 0.0}, {2.0, 0.3, 0.0, 0.0, 0.4}}};
  const Disturbance d(p, 2, 1);
  const double t = 0.8;
  const Vec2 h = Vec2(0.1, -0.2) + std::cos(2.0 * t) * Vec2(0.3, 0.0) + std::sin(2.0 * t) * Vec2(0.0, 0.4);
  EXPECT_NEAR((d.force(0, t, Vec2(3.0, 4.0)) - 5.0 * h).norm(), 0.0, 1e-14);
  EXPECT_EQ(d.force(1, t, Vec2(3.0, 4.0)).norm(), 0.0);  // past the list: no disturbance
}

Parameters parse(const nlohmann::json& parameters) {
  JsonObjectReader reader(parameters, "scene.json", "parameters");
  return parameters_from_json(reader);
}

TEST(HarmonicParameters, RoundTripAndAppearOnlyForTheirModel) {
  EXPECT_FALSE(parameters_to_json(Parameters{})["disturbance"].contains("harmonics"));  // other runs keep their bytes
  Parameters p;
  p.disturbance.model = "harmonic";
  p.disturbance.harmonics = {{{0.0, 0.25, -0.5, 0.0, 0.0}, {1.5, 0.1, 0.2, 0.3, 0.4}}, {}};
  const nlohmann::json j = parameters_to_json(p);
  const Parameters back = parse(j);
  ASSERT_EQ(back.disturbance.harmonics.size(), 2U);
  ASSERT_EQ(back.disturbance.harmonics[0].size(), 2U);
  EXPECT_EQ(back.disturbance.harmonics[0][1].omega_rad_s, 1.5);
  EXPECT_EQ(back.disturbance.harmonics[0][1].b_y, 0.4);
  EXPECT_EQ(parameters_to_json(back), j);
}

TEST(HarmonicParameters, BadInputNamesTheField) {
  const auto message = [](const nlohmann::json& disturbance) {
    try {
      parse({{"disturbance", disturbance}});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message({{"harmonics", nlohmann::json::array()}}).find("parameters.disturbance.harmonics"),
            std::string::npos);
  const nlohmann::json bad_term = {{"model", "harmonic"},
                                   {"harmonics", {{{{"omega_rad_s", -1.0}, {"a", {0, 0}}, {"b", {0, 0}}}}}}};
  EXPECT_NE(message(bad_term).find("parameters.disturbance.harmonics[0][0].omega_rad_s"), std::string::npos);
  EXPECT_NE(message({{"model", "harmonic"}, {"harmonics", {1.0}}}).find("harmonics[0]"), std::string::npos);
}

// A summary of two robots whose monitors found what the tests below set.
RunSummary two_robot_summary() {
  RunSummary s;
  s.status = RunStatus::kSuccess;
  s.robots.resize(2);
  s.monitors.min_clearance_obstacle_m = 0.2;
  s.monitors.min_clearance_robot_m = 0.1;
  s.monitors.min_clearance_obstacle_between_m = 0.15;
  s.monitors.min_clearance_robot_between_m = 0.05;
  s.monitors.lyapunov_max_excess = -0.3;
  return s;  // (no escape: min_funnel_margin_m stays "none")
}

TEST(FalsifyMargins, ReadTheSummaryOfEachObjective) {
  RunSummary s = two_robot_summary();
  EXPECT_EQ(read_margin(s, FalsifyObjective::kClearance).margin, 0.1);  // the rows, not the between-steps bound
  EXPECT_EQ(read_margin(s, FalsifyObjective::kClearance).between_steps_bound, 0.05);
  EXPECT_TRUE(std::isinf(read_margin(s, FalsifyObjective::kFunnel).margin));
  EXPECT_EQ(read_margin(s, FalsifyObjective::kLyapunov).margin, 0.3);
  EXPECT_FALSE(read_margin(s, FalsifyObjective::kLyapunov).violation);
  s.monitors.lyapunov_max_excess = 0.01;
  s.monitors.lyapunov_violations = 2;
  s.monitors.disturbance_violations = 1;
  EXPECT_TRUE(read_margin(s, FalsifyObjective::kLyapunov).violation);
  // a clearance the safety monitor could not prove (between steps) is a violation at a positive row margin
  EXPECT_FALSE(read_margin(s, FalsifyObjective::kClearance).violation);
  s.monitors.safety_violations = 1;
  s.monitors.min_clearance_robot_between_m = 1e300;  // (written null: not proven)
  EXPECT_TRUE(read_margin(s, FalsifyObjective::kClearance).violation);
  EXPECT_EQ(read_margin(s, FalsifyObjective::kClearance).margin, 0.1);
  EXPECT_EQ(read_margin(s, FalsifyObjective::kClearance).between_steps_bound, 0.15);
  EXPECT_FALSE(read_margin(s, FalsifyObjective::kLyapunov).admissible);
}

// A run whose robot left the workspace box is a clearance violation at any margin (check fails its workspace
// claim); the other objectives do not read the event.
TEST(FalsifyMargins, ARobotLeavingTheWorkspaceIsAClearanceViolationWhateverTheMargin) {
  test::TempDir dir;
  RunSummary summary = two_robot_summary();
  summary.status = RunStatus::kTimeout;
  std::ofstream(dir.path() / "summary.json") << to_json(summary).dump();
  const auto write_events = [&](const std::string& lines) { std::ofstream(dir.path() / "events.jsonl") << lines; };
  const std::string arrival = R"({"detail":"","robots":[1],"size":0.0,"t":2.0,"type":"arrival"})"
                              "\n";
  write_events(arrival);
  MarginReading r = read_run_margin(dir.path(), FalsifyObjective::kClearance);
  EXPECT_FALSE(r.violation);
  EXPECT_EQ(r.workspace_exits, 0U);
  EXPECT_EQ(r.margin, 0.1);
  write_events(arrival + R"({"detail":"robot 0 leaves","robots":[0],"size":0.0,"t":3.0,"type":"left_workspace"})"
                         "\n"
                         R"({"detail":"robot 1 leaves","robots":[1],"size":0.0,"t":4.0,"type":"left_workspace"})"
                         "\n");
  r = read_run_margin(dir.path(), FalsifyObjective::kClearance);
  EXPECT_TRUE(r.violation);
  EXPECT_EQ(r.workspace_exits, 2U);
  EXPECT_EQ(r.margin, 0.1);  // the margin is still the rows' clearance
  EXPECT_TRUE(worse(r, read_margin(summary, FalsifyObjective::kClearance)));
  EXPECT_FALSE(read_run_margin(dir.path(), FalsifyObjective::kLyapunov).violation);
  EXPECT_EQ(read_run_margin(dir.path(), FalsifyObjective::kLyapunov).workspace_exits, 0U);
}

}  // namespace
}  // namespace certnav
