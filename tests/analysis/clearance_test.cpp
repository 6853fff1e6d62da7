// The clearance tools: the Verlet-list cache gives exactly what a full query gives, and the
// between-step bound is a lower bound of the clearance along the motion it is given.
#include "certnav/analysis/clearance.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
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
    for (std::size_t i = 0; i < x.size(); ++i)
      ASSERT_EQ(cached.obstacle_m[i], full.obstacle_m[i]) << "step " << k << " robot " << i;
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

// A wall of many short segments (a polygon approximating a circle, like a traced map's pixel edges).
ObstacleGeometry ring() {
  Polygon p;
  for (int k = 0; k < 400; ++k) {
    const double a = 2.0 * M_PI * k / 400.0;
    p.outer.push_back({5.0 + 2.0 * std::cos(a), 5.0 + 2.0 * std::sin(a)});
  }
  return ObstacleGeometry({p}, {}, std::nullopt);
}

TEST(ClearanceCache, ItsShortlistGivesTheBitsAndTheWitnessOfEverySegment) {
  const ObstacleGeometry g = ring();
  std::vector<int> every(g.segments().size());
  for (std::size_t k = 0; k < every.size(); ++k) every[k] = static_cast<int>(k);
  const std::vector<double> radii{0.1, 0.2};
  ClearanceCache cache(g, radii.size(), 0.1);
  std::mt19937_64 random(11);
  std::normal_distribution<double> step(0.0, 0.03);
  std::vector<Vec2> x{{2.5, 5.0}, {8.0, 7.5}};
  for (int k = 0; k < 3000; ++k) {
    for (Vec2& p : x) p += Vec2(step(random), step(random));
    const ClearanceSnapshot cached = cache.measure(x, radii);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const DistanceBound all = g.distance_among(x[i], every);
      ASSERT_EQ(cached.obstacle_m[i], std::nextafter(all.lower_m - radii[i], -1e300)) << "step " << k << " robot " << i;
      ASSERT_EQ(cached.obstacle_witness_segment[i], all.segment) << "step " << k << " robot " << i;
    }
  }
}

TEST(ClearanceBetween, TheSweepGivesTheDoubleLoopsBoundsAndPair) {
  std::mt19937_64 random(13);
  std::uniform_real_distribution<double> coordinate(0.0, 6.0), reach(0.0, 0.05);
  SweepOrder sweep;
  for (int round = 0; round < 200; ++round) {
    const std::size_t n = 2 + static_cast<std::size_t>(round % 40);
    std::vector<Vec2> xa(n), xb(n);
    std::vector<double> radii(n), d(n);
    ClearanceSnapshot ca, cb;
    for (std::size_t i = 0; i < n; ++i) {
      xa[i] = {coordinate(random), coordinate(random)};
      xb[i] = xa[i] + Vec2(reach(random), reach(random));
      radii[i] = 0.1 + 0.1 * reach(random);
      d[i] = 2.0 * reach(random);
      ca.obstacle_m.push_back(1.0);
      cb.obstacle_m.push_back(1.0);
    }
    // The double loop the sweep replaces, pair by pair in (i, j) order.
    BetweenSteps loop{1e300, -1, std::numeric_limits<double>::infinity(), -1, -1};
    const double r_max = *std::max_element(radii.begin(), radii.end());
    const double t_max = 2.0 * *std::max_element(d.begin(), d.end());
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        if ((xa[i] - xa[j]).norm() - 2.0 * r_max > 2.0 * t_max + loop.robot_m) continue;
        const auto lower_of = [&](const Vec2& p, const Vec2& q) {
          const double s = radii[i] + radii[j];
          return (p - q).norm() - s - 4.0 * std::numeric_limits<double>::epsilon() * ((p - q).norm() + s);
        };
        const double lower =
            std::max(lower_of(xb[i], xb[j]) - (d[i] + d[j]), lower_of(xa[i], xa[j]) - 2.0 * (d[i] + d[j]));
        if (lower < loop.robot_m) loop = {1e300, -1, lower, static_cast<int>(i), static_cast<int>(j)};
      }
    }
    const BetweenSteps swept = clearance_between(ca, cb, d, xa, xb, radii, sweep);
    ASSERT_EQ(swept.robot_m, loop.robot_m) << "round " << round;
    ASSERT_EQ(swept.robot_a, loop.robot_a) << "round " << round;
    ASSERT_EQ(swept.robot_b, loop.robot_b) << "round " << round;
  }
}

}  // namespace
}  // namespace certnav
