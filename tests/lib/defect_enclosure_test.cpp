// The defect proof: genuine closed-loop trajectories (integrated far more finely than the knots) are proven
// within 1e-4 m/s² of the seed's disturbance at every instant; a small extra force, another seed's
// disturbance, no disturbance, another path are proven out of it.
#include "certnav/lib/defect_enclosure.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

namespace certnav {
namespace {

constexpr double kDelta = 1e-4;

// Two robots passing each other beside an obstacle disc, their barriers in range on the way (robot 0
// crosses the disc's sensing range), with the paper's sinusoidal disturbance: every term of the law acts.
struct Crossing {
  Parameters p = [] {
    Parameters q;
    q.field.k_goal = 0.2;
    q.field.goal_speed_m_s = 0.0;  // (the paper's quadratic goal term)
    return q;
  }();
  std::vector<Vec2> goals{{2.0, 0.15}, {0.0, -0.15}};
  FieldPolicy policy{p.field, {0.1, 0.1}, goals, {Disc{{1.0, 0.42}, 0.1}}};
  std::vector<Vec2> starts{{0.0, 0.15}, {2.0, -0.15}};
};

using Force = std::function<Vec2(std::size_t, double)>;

// RK4 with steps of 1e-4 s, rows every `row_step` seconds: the rows' errors are far below the proof's δ.
std::vector<Knot> integrate(ClosedLoop& loop, const std::vector<Vec2>& x0, double t0, double t1, double row_step,
                            const Force& extra = nullptr) {
  const std::size_t n = x0.size();
  std::vector<double> y(4 * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    y[4 * i] = x0[i].x();
    y[4 * i + 1] = x0[i].y();
  }
  const auto f = [&](double t, const std::vector<double>& s) {
    std::vector<double> d(s.size());
    loop.derivative(t, s.data(), d.data());
    if (extra) {
      for (std::size_t i = 0; i < n; ++i) {
        const Vec2 a = extra(i, t);
        d[4 * i + 2] += a.x();
        d[4 * i + 3] += a.y();
      }
    }
    return d;
  };
  std::vector<Knot> rows;
  const auto record = [&](double t) {
    Knot k{t, std::vector<Vec2>(n), std::vector<Vec2>(n), std::vector<Vec2>(n), {}};
    for (std::size_t i = 0; i < n; ++i) {
      k.x[i] = {y[4 * i], y[4 * i + 1]};
      k.v[i] = {y[4 * i + 2], y[4 * i + 3]};
    }
    rows.push_back(k);
  };
  const double h = 1e-4;
  const auto per_row = static_cast<long>(std::lround(row_step / h));
  const auto steps = static_cast<long>(std::lround((t1 - t0) / h));
  record(t0);
  for (long k = 0; k < steps; ++k) {
    const double t = t0 + static_cast<double>(k) * h;
    const auto add = [&](const std::vector<double>& a, const std::vector<double>& b, double c) {
      std::vector<double> r(a.size());
      for (std::size_t j = 0; j < a.size(); ++j) r[j] = a[j] + c * b[j];
      return r;
    };
    const auto k1 = f(t, y), k2 = f(t + h / 2, add(y, k1, h / 2)), k3 = f(t + h / 2, add(y, k2, h / 2)),
               k4 = f(t + h, add(y, k3, h));
    for (std::size_t j = 0; j < y.size(); ++j) y[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    if ((k + 1) % per_row == 0) record(t0 + static_cast<double>(k + 1) * h);
  }
  return rows;
}

// The knots' accelerations from the closed loop the proof is about (not the one that made the rows).
void set_accelerations(ClosedLoop& loop, std::vector<Knot>& knots) {
  for (Knot& k : knots) k.a = loop.accelerations(k.t, k.x, k.v);
}

// How the knot intervals of a trajectory fared: proven within δ, not proven but with a switch of the law's
// branch inside (a sensing-range crossing: no polynomial follows its jerk jump), neither; and the share of
// intervals proven to need more than a given force.
struct Proof {
  std::size_t intervals = 0, proven = 0, switching = 0, other = 0, above = 0;
  std::vector<double> switching_t, other_t;  ///< where those intervals begin
};

Proof prove_field(const DefectProver& prover, const std::vector<Knot>& knots, double force = 5e-4) {
  Proof out;
  for (std::size_t k = 1; k < knots.size(); ++k) {
    const DefectEnclosure e = prover.field(knots[k - 1], knots[k], kDelta);
    ++out.intervals;
    if (e.bound <= kDelta) {
      ++out.proven;
    } else if (e.kink_bound > 0.0) {
      ++out.switching;
      out.switching_t.push_back(knots[k - 1].t);
    } else {
      ++out.other;
      out.other_t.push_back(knots[k - 1].t);
    }
    if (e.lower > force) ++out.above;
  }
  return out;
}

TEST(QuinticHermite, MeetsBothKnots) {
  const Knot a{1.0, {{0.5, -1.0}}, {{0.2, 0.3}}, {{-1.0, 2.0}}, {}};
  const Knot b{1.25, {{0.56, -0.9}}, {{0.25, 0.5}}, {{0.5, 1.0}}, {}};
  for (const auto& [t, knot] : {std::pair<double, const Knot*>{a.t, &a}, {b.t, &b}}) {
    const QuinticState q = quintic_hermite(a, b, t);
    EXPECT_NEAR((q.x[0] - knot->x[0]).norm(), 0.0, 1e-14);
    EXPECT_NEAR((q.v[0] - knot->v[0]).norm(), 0.0, 1e-13);
    EXPECT_NEAR((q.a[0] - knot->a[0]).norm(), 0.0, 1e-11);
  }
}

// X's distance from the cubic through a step's rows: never below what sampling finds, and close to it.
struct StepOnQuintic {
  Knot a{10.0, {{50.5, -81.0}, {3.0, 2.0}}, {{0.2, 0.3}, {-0.4, 0.0}}, {{-1.0, 2.0}, {0.3, -0.2}}, {}};
  Knot b{10.25, {{50.56, -80.9}, {2.9, 2.02}}, {{0.25, 0.5}, {-0.35, 0.1}}, {{0.5, 1.0}, {0.1, 0.4}}, {}};
  double t0 = 10.05, t1 = 10.12;
  // the rows: X's own positions and velocities at t0 and t1, moved by dx and dv at t1
  StepCubic cubic(const Vec2& dx = Vec2::Zero(), const Vec2& dv = Vec2::Zero()) const {
    const QuinticState x0 = quintic_hermite(a, b, t0), x1 = quintic_hermite(a, b, t1);
    std::vector<Vec2> xb = x1.x, vb = x1.v;
    xb[1] += dx;
    vb[1] += dv;
    return step_cubic(t0, x0.x, x0.v, t1, xb, vb);
  }
  double sampled(const StepCubic& p) const {
    double out = 0.0;
    for (int k = 0; k <= 2000; ++k) {
      const double t = t0 + (t1 - t0) * k / 2000.0, s = t - p.tb;
      const QuinticState x = quintic_hermite(a, b, t);
      for (std::size_t i = 0; i < 2; ++i) {
        const Vec2 h = p.x[i] + s * (p.v[i] + s * (p.c2[i] + s * p.c3[i]));
        out = std::max(out, (x.x[i] - h).norm());
      }
    }
    return out;
  }
};

TEST(DistanceToCubic, EnclosesWhatSamplingFindsAndStaysCloseToIt) {
  const StepOnQuintic q;
  for (const auto& [dx, dv] : {std::pair{Vec2(0.0, 0.0), Vec2(0.0, 0.0)},
                               {Vec2(3e-6, -1e-6), Vec2(0.0, 0.0)},
                               {Vec2(0.0, 0.0), Vec2(1e-3, 5e-4)}}) {
    const StepCubic p = q.cubic(dx, dv);
    const double bound = distance_to_cubic(q.a, q.b, q.t0, q.t1, p), seen = q.sampled(p);
    EXPECT_GE(bound, seen);
    EXPECT_LE(bound, 1.5 * seen + 1e-12) << "dx " << dx.transpose() << ", dv " << dv.transpose();
  }
  // A row a millimetre off X: the cubic through it is at least that far from X there.
  EXPECT_GE(distance_to_cubic(q.a, q.b, q.t0, q.t1, q.cubic(Vec2(1e-3, 0.0))), 1e-3);
  // Over part of the step only, and at its left row (where the cubic meets X) only a rounding.
  EXPECT_LE(distance_to_cubic(q.a, q.b, q.t0, q.t0 + 1e-9, q.cubic(Vec2(1e-3, 0.0))), 1e-9);
}

// The least margin of a disc of 0.2 m in the box [0, 10]² along the cubic of a step of 1 s, sampled.
double sampled_margin(const StepCubic& p, double ta) {
  double least = 1e300;
  for (int k = 0; k <= 4000; ++k) {
    const double s = (ta - p.tb) * (1.0 - k / 4000.0);
    const Vec2 x = p.x[0] + s * (p.v[0] + s * (p.c2[0] + s * p.c3[0]));
    least = std::min({least, x.x() - 0.2, 9.8 - x.x(), x.y() - 0.2, 9.8 - x.y()});
  }
  return least;
}

TEST(WorkspaceMarginOnCubic, IsBelowWhatSamplingFindsCloseToItAndSeesADiscLeaveBetweenTheRows) {
  const Box box{{0, 0}, {10, 10}};
  // From (1, 5) to (2, 5) in a second at rest at both ends: the least margin is 0.8 m, at the start; the
  // bound within 3% of the step's travel (a step of the runs moves millimetres).
  const StepCubic along = step_cubic(3.0, {{1, 5}}, {{0, 0}}, 4.0, {{2, 5}}, {{0, 0}});
  const double bound = workspace_margin_on_cubic(along, 3.0, box, {0.2});
  EXPECT_LE(bound, sampled_margin(along, 3.0));
  EXPECT_GE(bound, sampled_margin(along, 3.0) - 0.03);
  // Both rows 0.1 m inside the margin (x = 0.3), each velocity 2 m/s towards the wall at the first row and
  // away from it at the second: the cubic swings to x = 0.3 − 0.25 = 0.05 between them, the disc 0.15 m
  // over the side; the rows alone would not show it.
  const StepCubic swing = step_cubic(0.0, {{0.3, 5}}, {{-2, 0}}, 1.0, {{0.3, 5}}, {{2, 0}});
  const double seen = sampled_margin(swing, 0.0);
  ASSERT_LT(seen, -0.1);
  EXPECT_LE(workspace_margin_on_cubic(swing, 0.0, box, {0.2}), seen);
}

TEST(DefectProver, ProvesAGenuineFieldTrajectoryAndOnlyIt) {
  Crossing s;
  const Disturbance disturbance(s.p.disturbance, 2, 7);
  ClosedLoop loop(s.policy, disturbance, ControlLaw::kCorrected, s.p, s.goals, 0.01);
  std::vector<Knot> knots = integrate(loop, s.starts, 0.0, 6.0, 0.01);
  set_accelerations(loop, knots);
  const DefectProver prover(s.policy, ControlLaw::kCorrected, disturbance, s.p, 0.01);
  const Proof genuine = prove_field(prover, knots);
  EXPECT_EQ(genuine.other, 0U);
  EXPECT_LE(genuine.switching, 2U);  // (robot 0 enters and leaves the disc's sensing range)
  EXPECT_EQ(genuine.proven + genuine.switching, genuine.intervals);
  EXPECT_LE(genuine.above, genuine.switching);  // (nothing proven to need an extra force but there)

  // A force of 1 mm/s² on robot 0 the whole time: proven out of δ (the defect is that force).
  std::vector<Knot> forced = integrate(loop, s.starts, 0.0, 6.0, 0.01,
                                       [](std::size_t i, double) { return i == 0 ? Vec2(1e-3, 0.0) : Vec2::Zero(); });
  set_accelerations(loop, forced);
  const Proof pushed = prove_field(prover, forced);
  EXPECT_EQ(pushed.proven, 0U);
  EXPECT_GE(pushed.above, pushed.intervals * 99 / 100);
  // Each robot's bound is its own: robot 1 moves as the law has it beside the forced robot 0 (its rows were
  // integrated with robot 0's), and is proven within δ wherever the law keeps its branch.
  std::size_t robot_1_proven = 0, robot_0_proven = 0;
  for (std::size_t k = 1; k < forced.size(); ++k) {
    const DefectEnclosure e = prover.field(forced[k - 1], forced[k], kDelta);
    ASSERT_EQ(e.robot_bound.size(), 2U);
    EXPECT_EQ(e.bound, std::max(e.robot_bound[0], e.robot_bound[1]));
    robot_0_proven += e.robot_bound[0] <= kDelta ? 1U : 0U;
    robot_1_proven += e.robot_bound[1] <= kDelta ? 1U : 0U;
  }
  EXPECT_EQ(robot_0_proven, 0U);
  EXPECT_GE(robot_1_proven + genuine.switching, pushed.intervals);

  // The genuine rows claimed for another seed, or for no disturbance: proven out.
  const Disturbance other(s.p.disturbance, 2, 8);
  ClosedLoop other_loop(s.policy, other, ControlLaw::kCorrected, s.p, s.goals, 0.01);
  std::vector<Knot> swapped = knots;
  set_accelerations(other_loop, swapped);
  EXPECT_GE(prove_field(DefectProver(s.policy, ControlLaw::kCorrected, other, s.p, 0.01), swapped, 1e-3).above,
            genuine.intervals * 9 / 10);
  Parameters calm = s.p;
  calm.disturbance.model = "none";
  const Disturbance none(calm.disturbance, 2, 7);
  ClosedLoop calm_loop(s.policy, none, ControlLaw::kCorrected, calm, s.goals, 0.01);
  std::vector<Knot> undisturbed = knots;
  set_accelerations(calm_loop, undisturbed);
  EXPECT_GE(prove_field(DefectProver(s.policy, ControlLaw::kCorrected, none, calm, 0.01), undisturbed, 1e-3).above,
            genuine.intervals * 9 / 10);
  // And the printed law's rows are not the corrected law's.
  ClosedLoop printed_loop(s.policy, disturbance, ControlLaw::kPrinted, s.p, s.goals, 0.01);
  std::vector<Knot> printed = knots;
  set_accelerations(printed_loop, printed);
  EXPECT_GE(prove_field(DefectProver(s.policy, ControlLaw::kPrinted, disturbance, s.p, 0.01), printed, 1e-3).above,
            genuine.intervals * 9 / 10);
}

// The goal pull bounded (FieldParameters::goal_speed_m_s, the root's series in the proof): the genuine
// trajectory is proven, and the rows of the unbounded pull are proven out of it.
TEST(DefectProver, ProvesTheBoundedGoalPullAndTellsItFromTheUnbounded) {
  Crossing s;
  s.p.field.goal_speed_m_s = 0.1;  // (k = 0.2: robots 2 m from their goals pulled at 0.1 m/s, not 0.4)
  const FieldPolicy bounded(s.p.field, {0.1, 0.1}, s.goals, {Disc{{1.0, 0.42}, 0.1}});
  const Disturbance disturbance(s.p.disturbance, 2, 7);
  ClosedLoop loop(bounded, disturbance, ControlLaw::kCorrected, s.p, s.goals, 0.01);
  std::vector<Knot> knots = integrate(loop, s.starts, 0.0, 6.0, 0.01);
  set_accelerations(loop, knots);
  const Proof genuine = prove_field(DefectProver(bounded, ControlLaw::kCorrected, disturbance, s.p, 0.01), knots);
  EXPECT_EQ(genuine.other, 0U);
  EXPECT_EQ(genuine.proven + genuine.switching, genuine.intervals);
  Parameters unbounded = s.p;
  unbounded.field.goal_speed_m_s = 0.0;
  const FieldPolicy plain(unbounded.field, {0.1, 0.1}, s.goals, {Disc{{1.0, 0.42}, 0.1}});
  ClosedLoop plain_loop(plain, disturbance, ControlLaw::kCorrected, unbounded, s.goals, 0.01);
  std::vector<Knot> claimed = knots;
  set_accelerations(plain_loop, claimed);
  EXPECT_GE(prove_field(DefectProver(plain, ControlLaw::kCorrected, disturbance, unbounded, 0.01), claimed, 1e-3).above,
            genuine.intervals * 9 / 10);
}

// Whatever the rows' spacing, the proof holds but next to the sensing-range crossings (where a step that
// ends at a crossing still carries its jerk jump in its neighbour's polynomial).
TEST(DefectProver, EveryRowLayoutOfTheSameTrajectoryProvesButAtTheSwitches) {
  Crossing s;
  const Disturbance disturbance(s.p.disturbance, 2, 3);
  ClosedLoop loop(s.policy, disturbance, ControlLaw::kCorrected, s.p, s.goals, 0.01);
  const DefectProver prover(s.policy, ControlLaw::kCorrected, disturbance, s.p, 0.01);
  for (const double row_step : {0.0025, 0.005, 0.01}) {
    std::vector<Knot> knots = integrate(loop, s.starts, 0.0, 4.0, row_step);
    set_accelerations(loop, knots);
    const Proof proof = prove_field(prover, knots);
    EXPECT_GE(proof.proven, proof.intervals * 97 / 100) << "rows every " << row_step << " s";
    EXPECT_LE(proof.switching, 4U) << "rows every " << row_step << " s";
    for (const double t : proof.other_t) {
      const bool near = std::any_of(proof.switching_t.begin(), proof.switching_t.end(),
                                    [&](double u) { return std::fabs(u - t) <= 3.0 * row_step + 1e-9; });
      EXPECT_TRUE(near) << "rows every " << row_step << " s: interval at t = " << t << " far from every switch";
    }
  }
}

// A field piece is bounded only where every barrier margin is proven positive over it: X that dips into a
// disc's barrier between two knots whose own margins are positive is never proven, however finely it is cut
// (so a field phase proven whole keeps every d_ik and d_ij of X positive: claim barrier_margins on X).
TEST(DefectProver, NoPieceIsProvenWhereABarrierMarginMayReachZero) {
  Crossing s;
  const Disturbance disturbance(s.p.disturbance, 2, 3);
  const DefectProver prover(s.policy, ControlLaw::kCorrected, disturbance, s.p, 0.01);
  // Robot 0 straight through the disc at (1, 0.42) in 0.2 s: d_ik > 0 at both knots, < 0 at the middle.
  Knot a{1.0, {{0.6, 0.42}, {0.0, -0.15}}, {{4.0, 0.0}, {0.0, 0.0}}, {{0.0, 0.0}, {0.0, 0.0}}, {}};
  Knot b{1.2, {{1.4, 0.42}, {0.0, -0.15}}, {{4.0, 0.0}, {0.0, 0.0}}, {{0.0, 0.0}, {0.0, 0.0}}, {}};
  const QuinticState mid = quintic_hermite(a, b, 1.1);
  const auto margin = [&](const Vec2& x) {
    const double r = 0.1 + 0.1;
    return (x - Vec2(1.0, 0.42)).squaredNorm() - r * r - s.p.field.sigma_o_m2;
  };
  ASSERT_GT(margin(a.x[0]), 0.0);
  ASSERT_GT(margin(b.x[0]), 0.0);
  ASSERT_LT(margin(mid.x[0]), 0.0);
  const DefectEnclosure e = prover.field(a, b, 1e6, 16);
  EXPECT_TRUE(std::isinf(e.bound)) << e.bound;
  EXPECT_TRUE(std::isinf(e.robot_bound[0]));
  // (robot 1 far from both: its own bound is finite, the blame is robot 0's)
  EXPECT_TRUE(std::isfinite(e.robot_bound[1]));
  // The same motion beside the disc, its margin positive throughout: bounded (not proven: it is no solution).
  for (Knot* k : {&a, &b}) k->x[0].y() = 0.0;
  EXPECT_GT(margin(quintic_hermite(a, b, 1.1).x[0]), 0.0);
  EXPECT_TRUE(std::isfinite(prover.field(a, b, 1e6, 16).robot_bound[0]));
}

TEST(DefectProver, ProvesAnEscapeOnItsPathAndNotOnAnother) {
  Crossing s;
  s.p.disturbance.model = "harmonic";
  s.p.disturbance.amplitude_max = 0.3;
  s.p.disturbance.harmonics = {{{1.5, 0.4, -0.2, 0.1, 0.3}}, {{0.7, -0.5, 0.2, 0.6, 0.1}}};
  const Disturbance disturbance(s.p.disturbance, 2, 1);
  const double rho = 0.01;
  ClosedLoop loop(s.policy, disturbance, ControlLaw::kCorrected, s.p, s.goals, rho);
  const std::vector<std::vector<Vec2>> path{{{0.0, 0.15}}, {{0.3, 0.25}}, {{0.5, -0.05}}};
  const EscapeMotion motion = escape_motion(path, {0}, s.starts, 0.0, 0.5);
  loop.begin_escape(motion);
  std::vector<Knot> knots = integrate(loop, s.starts, 0.0, motion.end_s, 0.01);
  set_accelerations(loop, knots);
  const DefectProver prover(s.policy, ControlLaw::kCorrected, disturbance, s.p, rho);
  // Proven everywhere but in the two steps where the path passes a waypoint (x_d's jerk jumps there).
  std::size_t unproven = 0;
  for (std::size_t k = 1; k < knots.size(); ++k) {
    const DefectEnclosure e = prover.escape(knots[k - 1], knots[k], motion, kDelta);
    if (!(e.bound <= kDelta)) {
      ++unproven;
      EXPECT_GT(e.kink_bound, 0.0) << "t = " << knots[k - 1].t;
    }
  }
  EXPECT_LE(unproven, 2U);

  // The same rows claimed to track a path moved by 1 mm.
  const std::vector<std::vector<Vec2>> moved{{{0.0, 0.15}}, {{0.3, 0.251}}, {{0.5, -0.049}}};
  const EscapeMotion other = escape_motion(moved, {0}, s.starts, 0.0, 0.5);
  loop.begin_escape(other);
  std::vector<Knot> claimed = knots;
  set_accelerations(loop, claimed);
  std::size_t above = 0;
  for (std::size_t k = 1; k < claimed.size(); ++k)
    above += prover.escape(claimed[k - 1], claimed[k], other, kDelta).lower > 1e-3 ? 1U : 0U;
  EXPECT_GE(above, (claimed.size() - 1) * 9 / 10);
}

// The disturbance that makes X exact is admissible (‖f*‖ ≤ λ‖Ẋ‖) where the robots move; at rest only if it is
// zero: any defect there, however small, exceeds λ‖v‖ ≈ 0.
TEST(DefectProver, AdmissibilityIsProvenWhileMovingAndAtRestOnlyWithoutADefect) {
  Crossing s;
  const Disturbance disturbance(s.p.disturbance, 2, 7);
  ClosedLoop loop(s.policy, disturbance, ControlLaw::kCorrected, s.p, s.goals, 0.01);
  const DefectProver prover(s.policy, ControlLaw::kCorrected, disturbance, s.p, 0.01);
  std::vector<Knot> knots = integrate(loop, s.starts, 0.0, 3.0, 0.01);
  set_accelerations(loop, knots);
  double moving = 0.0, lambda_star = 0.0;
  for (std::size_t k = 10; k < knots.size(); ++k) {
    const DefectEnclosure e = prover.field(knots[k - 1], knots[k], kDelta);
    moving += e.admissible_robot_s;
    lambda_star = std::max(lambda_star, e.lambda_star);
  }
  // λ*: the seed's ‖f_i‖/‖v_i‖ ≤ A_i ≤ amplitude_max, plus a defect of at most 1e-4 at 0.01 m/s or more
  EXPECT_GT(lambda_star, 0.0);
  EXPECT_LE(lambda_star, s.p.disturbance.amplitude_max + 1e-2);
  EXPECT_GE(moving, 0.5 * 2.0 * (knots.back().t - knots[9].t));
  EXPECT_LE(moving, 2.0 * (knots.back().t - knots[9].t) + 1e-9);

  // Both robots resting at their goals (the law and the disturbance are zero there: f* = 0 is admissible), then
  // robot 0 claimed 1 nm off at one row: a defect of ~1e-4 m/s² at a speed of ~1e-7 m/s.
  std::vector<Knot> resting = integrate(loop, s.goals, 0.0, 0.1, 0.01);
  set_accelerations(loop, resting);
  const double h = resting[1].t - resting[0].t;
  EXPECT_NEAR(prover.field(resting[0], resting[1], kDelta).admissible_robot_s, 2.0 * h, 1e-12);
  resting[5].x[0].x() += 1e-9;
  set_accelerations(loop, resting);
  EXPECT_NEAR(prover.field(resting[4], resting[5], kDelta).admissible_robot_s, h, 1e-12);  // robot 1 alone
  EXPECT_NEAR(prover.field(resting[5], resting[6], kDelta).admissible_robot_s, h, 1e-12);
}

// The bound holds at every instant: the defect evaluated in plain arithmetic at 64 instants of every interval
// (the law at the quintic's state against its acceleration) never exceeds it, on the field trajectory that
// crosses sensing ranges (where only the first-order form holds) and on the escape that passes waypoints.
TEST(DefectProver, EveryBoundEnclosesTheDefectWhereverItIsSampled) {
  Crossing s;
  const Disturbance disturbance(s.p.disturbance, 2, 7);
  ClosedLoop loop(s.policy, disturbance, ControlLaw::kCorrected, s.p, s.goals, 0.01);
  const DefectProver prover(s.policy, ControlLaw::kCorrected, disturbance, s.p, 0.01);
  const auto sampled_defect = [&](const Knot& a, const Knot& b, double t) {
    const QuinticState q = quintic_hermite(a, b, t);
    const std::vector<Vec2> law = loop.accelerations(t, q.x, q.v);
    double e = 0.0;
    for (std::size_t i = 0; i < 2; ++i) e = std::max(e, (q.a[i] - law[i]).cwiseAbs().maxCoeff());
    return e;
  };
  const auto check = [&](const std::vector<Knot>& knots,
                         const std::function<DefectEnclosure(const Knot&, const Knot&)>& bound) {
    std::size_t switching = 0;
    for (std::size_t k = 1; k < knots.size(); ++k) {
      const DefectEnclosure e = bound(knots[k - 1], knots[k]);
      switching += e.kink_bound > 0.0 ? 1U : 0U;
      for (int j = 0; j <= 64; ++j) {
        const double t = knots[k - 1].t + (knots[k].t - knots[k - 1].t) * j / 64.0;
        EXPECT_LE(sampled_defect(knots[k - 1], knots[k], t), e.bound * (1 + 1e-9) + 1e-12) << "t = " << t;
      }
    }
    return switching;
  };
  // Rows 0.05 s apart: the polynomial's own error is large enough to be seen, and the bounds are tested.
  std::vector<Knot> field = integrate(loop, s.starts, 0.0, 6.0, 0.05);
  set_accelerations(loop, field);
  EXPECT_GT(check(field, [&](const Knot& a, const Knot& b) { return prover.field(a, b, kDelta); }), 0U);

  const std::vector<std::vector<Vec2>> path{{{0.0, 0.15}}, {{0.3, 0.25}}, {{0.5, -0.05}}};
  const EscapeMotion motion = escape_motion(path, {0}, s.starts, 0.0, 0.5);
  loop.begin_escape(motion);
  std::vector<Knot> escape = integrate(loop, s.starts, 0.0, motion.end_s, 0.02);
  set_accelerations(loop, escape);
  EXPECT_GT(check(escape, [&](const Knot& a, const Knot& b) { return prover.escape(a, b, motion, kDelta); }), 0U);
}

}  // namespace
}  // namespace certnav
