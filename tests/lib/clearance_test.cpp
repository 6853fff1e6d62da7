// Known answers for the exact geometry: clearances around the unit square [0,1]².
#include "certnav/lib/obstacle_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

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
  expect_encloses(g.distance({2.0, 0.5}), 1.0);             // facing an edge
  expect_encloses(g.distance({-0.25, 0.5}), 0.25);
  expect_encloses(g.distance({2.0, 2.0}), std::sqrt(2.0));  // facing a corner
  expect_encloses(g.distance({-3.0, -4.0}), 5.0);
  EXPECT_EQ(g.distance({0.5, 0.5}).upper_m, 0.0);           // inside
  EXPECT_EQ(g.distance({1.0, 0.5}).upper_m, 0.0);           // on the boundary (closed set)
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

TEST(ObstacleGeometry, CircleObstacles) {
  const ObstacleGeometry g({}, {Disc{{0.0, 0.0}, 1.0}}, std::nullopt);
  expect_encloses(g.distance({3.0, 4.0}), 4.0);
  EXPECT_TRUE(g.contains({0.6, 0.7}));
  expect_encloses(g.boundary_distance({0.0, 0.25}), 0.75);
  expect_encloses(g.segment_distance({-5.0, 2.0}, {5.0, 2.0}), 1.0);
}

}  // namespace
}  // namespace certnav
