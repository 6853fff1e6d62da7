// The reference flow's positions in two parts (FlowState::x_lo): what the closed-loop proof's knots keep of the
// flow below a double's rounding, so that a knot 1 ns from the next is not ~1e-14 m off it (DESIGN §4).
#include "reference_flow.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace certnav {
namespace {

TEST(ReferenceFlowState, AddedOffsetsAreKeptBelowADoublesRounding) {
  // 1000 steps of 1e-17 m at x = 100 m (a double's spacing there is 1.4e-14 m): as doubles, every step is
  // lost; in two parts, hi + lo is 100 + 1e-14 to within the rounding of lo (~1e-30 m).
  FlowState s{{Vec2(100.0, -100.0)}, {Vec2::Zero()}, {}};
  double plain = 100.0;
  for (int k = 0; k < 1000; ++k) {
    add_to_position(s, 0, Vec2(1e-17, -1e-17));
    plain += 1e-17;
  }
  EXPECT_EQ(plain, 100.0);  // (the loss the low parts prevent)
  // (hi − 100 is exact for hi near 100, so what is kept is read to within lo's own rounding)
  EXPECT_NEAR((s.x[0].x() - 100.0) + s.x_lo[0].x(), 1e-14, 1e-27);
  EXPECT_NEAR((s.x[0].y() + 100.0) + s.x_lo[0].y(), -1e-14, 1e-27);
  // A large offset moves the high part and keeps the remainder: (100 + 1e-14) + 0.1, with 0.1 as its double.
  add_to_position(s, 0, Vec2(0.1, 0.0));
  EXPECT_NEAR((s.x[0].x() - 100.0) - 0.1 + s.x_lo[0].x(), 1e-14, 1e-27);
  EXPECT_LE(std::abs(s.x_lo[0].x()), 7.2e-15);  // (at most half a double's spacing at 100.1 m)
}

}  // namespace
}  // namespace certnav
