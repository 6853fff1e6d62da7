// The clearance tools: the Verlet-list cache gives exactly what a full query gives, and the
// between-step bound is a lower bound of the clearance along the motion it is given.
#include "certnav/analysis/clearance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace certnav {
namespace {

ObstacleGeometry comb() {
  std::vector<Polygon> teeth;
  for (int k = 0; k < 6; ++k) {
    const double x = 1.5 * k;
    teeth.push_back({{{x, 0}, {x + 0.5, 0}, {x + 0.5, 3}, {x, 3}}, {}});
  }
  return ObstacleGeometry(teeth, {}, std::nullopt);
}

TEST(ClearanceCache, EqualsTheFullQueryAlongRandomWalks) {
  const ObstacleGeometry g = comb();
  const std::vector<double> radii{0.1, 0.15, 0.2};
  ClearanceCache cache(g, radii.size(), 0.1);
  std::mt19937_64 random(7);
  std::normal_distribution<double> step(0.0, 0.04);
  std::vector<Vec2> x{{0.9, 1.0}, {3.9, 2.0}, {6.9, 4.0}};
  for (int k = 0; k < 3000; ++k) {
    for (Vec2& p : x) p += Vec2(step(random), step(random));
    const ClearanceSnapshot cached = cache.measure(x, radii);
    const ClearanceSnapshot full = measure_clearances(g, x, radii);
    for (std::size_t i = 0; i < x.size(); ++i) ASSERT_EQ(cached.obstacle_m[i], full.obstacle_m[i]) << "step " << k << " robot " << i;
    ASSERT_EQ(cached.robot_m, full.robot_m);
  }
}

TEST(ClearanceBetween, IsALowerBoundAlongTheMotionAndFailsWhenTheReachIsUnderstated) {
  const ObstacleGeometry g = comb();
  const std::vector<double> radii{0.1};
  // A straight motion past a tooth's tip: from (0.25, 3.6) to (1.75, 3.6) passes 0.6 above (0.25..0.5, 3).
  const std::vector<Vec2> a{{-0.5, 3.6}}, b{{1.0, 3.6}};
  const ClearanceSnapshot ca = measure_clearances(g, a, radii), cb = measure_clearances(g, b, radii);
  double true_min = 1e300;
  for (int k = 0; k <= 1000; ++k) {
    const Vec2 p = a[0] + (b[0] - a[0]) * (k / 1000.0);
    true_min = std::min(true_min, measure_clearances(g, {p}, radii).obstacle_m[0]);
  }
  const double reach = (b[0] - a[0]).norm();  // sup over the motion of ‖x(t) − x(t_b)‖
  const BetweenSteps proven = clearance_between(ca, cb, {reach}, a, b, radii);
  EXPECT_LE(proven.obstacle_m, true_min);
  // A reach that understates the motion proves more than is true (which is why it must come from the polynomial).
  const BetweenSteps understated = clearance_between(ca, cb, {0.0}, a, b, radii);
  EXPECT_GT(understated.obstacle_m, true_min);
  EXPECT_NEAR(polynomial_reach({{1.5, 0.0}}, 1.0), 1.5, 1e-9);  // a straight motion's reach is its length
}

}  // namespace
}  // namespace certnav
