// The reference flow: its positions in two parts (FlowState::x_lo), what the closed-loop proof's knots keep of the
// flow below a double's rounding (DESIGN §4); and the flow of a few robots while the others keep to their quintics.
#include "reference_flow.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>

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

// Two robots in each other's sensing range: the flow of robot 0 alone, robot 1 on the quintic through two
// knots of the flow of both, meets the flow of both, and robot 1 is exactly on that quintic.
TEST(ReferenceFlowGroup, TheOthersKeepToTheirQuinticAndTheGroupMeetsTheFlowOfAll) {
  Parameters p;
  p.field.sensing_m2 = 0.5;
  const std::vector<Vec2> goals{{2.0, 0.1}, {-2.0, -0.1}};
  const FieldPolicy policy(p.field, {0.2, 0.2}, goals, {});
  const Disturbance disturbance(p.disturbance, 2, 3);
  ClosedLoop loop(policy, disturbance, ControlLaw::kCorrected, p, goals, 0.01);
  ReferenceFlow flow(loop);
  const FlowState start{{Vec2(0.0, 0.1), Vec2(0.6, -0.1)}, {Vec2(0.3, 0.0), Vec2(-0.3, 0.0)}, {}};
  const double t0 = 1.0, t1 = 1.005, mid = 1.002;
  const auto knot = [&](double t, const FlowState& s) {
    return Knot{t, s.x, s.v, loop.accelerations(t, s.x, s.v), s.x_lo};
  };
  const std::optional<FlowState> end = flow.advance(t0, start, t1);
  const std::optional<FlowState> both_mid = flow.advance(t0, start, mid);
  ASSERT_TRUE(end && both_mid);
  const Knot left = knot(t0, start), right = knot(t1, *end);
  // (the pair is in range: robot 0's law reads robot 1)
  std::vector<Vec2> moved = start.x;
  moved[1].x() += 0.1;
  EXPECT_GT((loop.accelerations(t0, moved, start.v)[0] - left.a[0]).norm(), 1e-3);

  flow.group(FlowGroup{{0}, {left, right}});
  const std::optional<FlowState> alone_end = flow.advance(t0, start, t1);
  const std::optional<FlowState> alone_mid = flow.advance(t0, start, mid);
  ASSERT_TRUE(alone_end && alone_mid);
  const QuinticState on = quintic_hermite(left, right, mid);
  EXPECT_NEAR((alone_mid->x[1] - on.x[1]).norm() + alone_mid->x_lo[1].norm(), 0.0, 1e-14);
  EXPECT_NEAR((alone_mid->v[1] - on.v[1]).norm(), 0.0, 1e-12);
  EXPECT_NEAR((alone_end->x[1] - end->x[1]).norm(), 0.0, 1e-15);
  // Robot 0 as in the flow of both, to the quintic's error in robot 1 (~1e-10 m over 5 ms)
  EXPECT_LT((alone_end->x[0] - end->x[0]).norm(), 1e-8);
  EXPECT_LT((alone_mid->v[0] - both_mid->v[0]).norm(), 1e-6);
  // and not as with robot 1 held where it started (the group's others are not left standing)
  flow.group(FlowGroup{{0}, {left, Knot{t1, start.x, {Vec2::Zero(), Vec2::Zero()}, left.a, {}}}});
  const std::optional<FlowState> held = flow.advance(t0, start, t1);
  ASSERT_TRUE(held);
  EXPECT_GT((held->x[0] - end->x[0]).norm(), 1e-6);
}

}  // namespace
}  // namespace certnav
