// Rest-to-rest quintic timing: C², zero speed at every waypoint, peak speed v_max, same geometry.
#include "certnav/lib/timed_path.hpp"

#include <gtest/gtest.h>

namespace certnav {
namespace {

TEST(TimedPath, RestToRestQuinticKeepsTheGeometryAndTheSpeedLimit) {
  const TimedPath path({{{0, 0}, {5, 5}}, {{2, 0}, {5, 6}}, {{2, 3}, {5, 6}}}, 0.5);
  EXPECT_NEAR(path.duration_s(), 1.875 * 2.0 / 0.5 + 1.875 * 3.0 / 0.5, 1e-12);
  double peak = 0.0;
  for (double t = 0.0; t <= path.duration_s(); t += 1e-3) {
    const PpcReference r = path.at(0, t);
    peak = std::max(peak, r.velocity.norm());
    // On the polygon: first leg on y = 0, second on x = 2.
    EXPECT_TRUE(std::fabs(r.position.y()) < 1e-12 || std::fabs(r.position.x() - 2.0) < 1e-12) << t;
  }
  EXPECT_NEAR(peak, 0.5, 1e-4);
  const double t1 = 1.875 * 2.0 / 0.5;
  EXPECT_NEAR(path.at(0, t1).velocity.norm(), 0.0, 1e-12);  // at rest at the corner
  EXPECT_NEAR((path.at(0, t1).position - Vec2(2, 0)).norm(), 0.0, 1e-12);
  // ẍ_d is continuous through the corner (both sides → 0) and matches finite differences inside.
  EXPECT_NEAR(path.at(0, t1 - 1e-6).acceleration.norm(), 0.0, 1e-4);
  EXPECT_NEAR(path.at(0, t1 + 1e-6).acceleration.norm(), 0.0, 1e-4);
  const double t = 1.3, h = 1e-6;
  const Vec2 fd = (path.at(0, t + h).velocity - path.at(0, t - h).velocity) / (2 * h);
  EXPECT_NEAR((fd - path.at(0, t).acceleration).norm(), 0.0, 1e-6);
  // Robot 1 moves 1 m on the first leg, in the same time: it is slower, never faster.
  EXPECT_LT(path.at(1, 0.5 * t1).velocity.norm(), 0.5);
}

}  // namespace
}  // namespace certnav
