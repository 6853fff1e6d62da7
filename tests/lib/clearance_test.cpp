// Known answers for the exact geometry: clearances around the unit square [0,1]².
#include "certnav/lib/obstacle_geometry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace certnav {
namespace {

ObstacleGeometry unit_square() {
  Polygon square{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {}};
  return ObstacleGeometry({square}, {}, std::nullopt);
}

// The enclosure must contain the exact value and be tight (a few ulps).
void expect_encloses(const DistanceBound& d, double exact) {
  EXPECT_LE(d.lower_m, exact);
  EXPECT_GE(d.upper_m, exact);
  EXPECT_LE(d.upper_m - d.lower_m, 1e-14 * std::max(1.0, exact));
}

TEST(ObstacleGeometry, PointClearanceKnownAnswers) {
  const ObstacleGeometry g = unit_square();
  expect_encloses(g.distance({2.0, 0.5}), 1.0);  // facing an edge
  expect_encloses(g.distance({-0.25, 0.5}), 0.25);
  expect_encloses(g.distance({2.0, 2.0}), std::sqrt(2.0));  // facing a corner
  expect_encloses(g.distance({-3.0, -4.0}), 5.0);
  EXPECT_EQ(g.distance({0.5, 0.5}).upper_m, 0.0);  // inside
  EXPECT_EQ(g.distance({1.0, 0.5}).upper_m, 0.0);  // on the boundary (closed set)
}

TEST(ObstacleGeometry, InsideTestIsExactOnTheBoundary) {
  const ObstacleGeometry g = unit_square();
  EXPECT_TRUE(g.contains({1.0, 1.0}));
  EXPECT_TRUE(g.contains({0.0, 0.3}));
  EXPECT_FALSE(g.contains({std::nextafter(1.0, 2.0), 0.5}));
  EXPECT_FALSE(g.contains({-1e-300, 0.5}));
}

TEST(ObstacleGeometry, DepthInsideTheSquare) {
  const ObstacleGeometry g = unit_square();
  expect_encloses(g.boundary_distance({0.5, 0.5}), 0.5);
  expect_encloses(g.boundary_distance({0.1, 0.6}), 0.1);
}

TEST(ObstacleGeometry, RobotDiscClearance) {
  const ObstacleGeometry g = unit_square();
  expect_encloses(g.disc_clearance({{1.5, 0.5}, 0.3}), 0.2);
  EXPECT_LT(g.disc_clearance({{1.2, 0.5}, 0.3}).upper_m, 0.0);  // overlapping the square
}

TEST(ObstacleGeometry, SweptDiscClearance) {
  const ObstacleGeometry g = unit_square();
  // A disc moving parallel to the top edge at height 1.5: clearance 0.5 − r.
  expect_encloses(g.swept_disc_clearance({-2.0, 1.5}, {3.0, 1.5}, 0.2), 0.3);
  // Moving diagonally past the corner (1,1): the line x + y = 3 is at distance 1/√2 from it.
  expect_encloses(g.segment_distance({3.0, 0.0}, {0.0, 3.0}), std::sqrt(0.5));
  // Crossing the square: 0, although both endpoints are clear.
  EXPECT_EQ(g.segment_distance({-1.0, 0.5}, {2.0, 0.5}).upper_m, 0.0);
}

TEST(ObstacleGeometry, AMotionOfLengthZeroIsItsPoint) {
  // A robot holding still while another moves (a make-way plan): its segment is a point. Beside the
  // square's right edge, in line with the bottom edge's extension (where a degenerate segment once counted
  // as collinear with the edge, at distance 0), and off every edge's line.
  const ObstacleGeometry g = unit_square();
  for (const Vec2& p : {Vec2{1.5, 0.0}, Vec2{2.0, 0.5}, Vec2{-0.5, 1.7}}) {
    const DistanceBound point = g.distance(p), still = g.segment_distance(p, p);
    EXPECT_LE(still.lower_m, point.upper_m) << p.transpose();
    EXPECT_GE(still.upper_m, point.lower_m) << p.transpose();
    EXPECT_GT(still.lower_m, 0.4) << p.transpose();
    EXPECT_TRUE(g.swept_clear(p, p, 0.4)) << p.transpose();
    EXPECT_FALSE(g.quick_crossing(p, p)) << p.transpose();
  }
  EXPECT_TRUE(g.quick_crossing({0.5, 0.5}, {0.5, 0.5}));  // inside: crossing, as any motion from there
}

TEST(ObstacleGeometry, CircleObstacles) {
  const ObstacleGeometry g({}, {Disc{{0.0, 0.0}, 1.0}}, std::nullopt);
  expect_encloses(g.distance({3.0, 4.0}), 4.0);
  EXPECT_TRUE(g.contains({0.6, 0.7}));
  expect_encloses(g.boundary_distance({0.0, 0.25}), 0.75);
  expect_encloses(g.segment_distance({-5.0, 2.0}, {5.0, 2.0}), 1.0);
}

TEST(ObstacleGeometry, ThePlannersClearTestsAgreeWithTheDistances) {
  // disc_clear and swept_clear (the planner's fast tests) must decide exactly what distance() and
  // segment_distance() prove, on a scene with a hole, a thin wall and a circle, at random points and
  // reaches — and be exact at a known boundary case.
  Polygon frame{{{0, 0}, {6, 0}, {6, 6}, {0, 6}}, {{{1, 1}, {1, 5}, {5, 5}, {5, 1}}}};
  Polygon wall{{{2.9, 1}, {3.1, 1}, {3.1, 3.5}, {2.9, 3.5}}, {}};
  const ObstacleGeometry g({frame, wall}, {Disc{{4.0, 4.0}, 0.3}}, std::nullopt);
  std::uint64_t state = 12345;
  const auto uniform = [&](double lo, double hi) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * static_cast<double>(state >> 11) * 0x1p-53;
  };
  int clear = 0, blocked = 0, swept_clear = 0, swept_blocked = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vec2 c(uniform(0.8, 5.2), uniform(0.8, 5.2));
    const double reach = uniform(0.0, 0.6);
    const DistanceBound d = g.distance(c);
    if (d.lower_m >= reach + 1e-12) {
      EXPECT_TRUE(g.disc_clear(c, reach)) << c.transpose() << " reach " << reach;
      ++clear;
    } else if (d.upper_m < reach - 1e-12) {
      EXPECT_FALSE(g.disc_clear(c, reach)) << c.transpose() << " reach " << reach;
      ++blocked;
    }
    const Vec2 e = c + Vec2(uniform(-1.0, 1.0), uniform(-1.0, 1.0));
    const DistanceBound s = g.segment_distance(c, e);
    if (s.lower_m >= reach + 1e-12) {
      EXPECT_TRUE(g.swept_clear(c, e, reach)) << c.transpose() << " → " << e.transpose() << " reach " << reach;
      ++swept_clear;
    } else if (s.upper_m < reach - 1e-12) {
      EXPECT_FALSE(g.swept_clear(c, e, reach)) << c.transpose() << " → " << e.transpose() << " reach " << reach;
      ++swept_blocked;
    }
  }
  // Both answers occur often enough for the comparison to mean something.
  EXPECT_GT(std::min({clear, blocked, swept_clear, swept_blocked}), 200)
      << clear << " " << blocked << " " << swept_clear << " " << swept_blocked;
  // Exactly 0.4 from the wall's face x = 2.9: clear at 0.4 − 1e-9, not at 0.4 + 1e-9.
  EXPECT_TRUE(g.disc_clear({2.5, 2.0}, 0.4 - 1e-9));
  EXPECT_FALSE(g.disc_clear({2.5, 2.0}, 0.4 + 1e-9));
  EXPECT_FALSE(g.swept_clear({2.0, 2.0}, {4.0, 2.0}, 0.01));       // through the wall
  EXPECT_TRUE(g.swept_clear({2.0, 4.0}, {4.0, 4.0 - 0.8}, 0.05));  // above the wall's top, clear of the circle
}

}  // namespace
}  // namespace certnav
