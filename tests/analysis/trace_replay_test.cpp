// The replay room of `certnav check` (analysis/src/trace_replay.hpp), in-process on a genuine hybrid run
// of Scene 1 with escapes: the genuine trace replays with no violation; a robot teleported by 0.5 m at one
// row leaves a position defect far above a genuine step's at that step;
// the trace replayed with another seed's disturbance has larger velocity defects in the bulk of its
// steps than with its own seed; and a disc put outside the workspace at one row is counted once.
#include "trace_replay.hpp"

#include "certnav/lib/defect_enclosure.hpp"
#include "escape_claims.hpp"
#include "test_utilities/genuine_runs.hpp"
#include "test_utilities/temp_dir.hpp"
#include "trace_faithfulness.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

namespace certnav {
namespace {

namespace fs = std::filesystem;

struct Prefix;

class TraceReplay : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<test::TempDir>();
    test::make_run(*dir_ / "run", Method::kHybrid, PlannerChoice::kEst);
    files_ = std::make_unique<test::RunFiles>(test::read_run_files(*dir_ / "run"));
    // The escapes as the check reconstructs them (the escapes room), which the replay tracks.
    escapes_ = std::make_unique<std::vector<ReplayEscape>>(
        check_escapes(*dir_ / "run", run().summary, run().prepared, run().funnel, run().trace, run().events).escapes);
    genuine_ = std::make_unique<ReplayFindings>(replay(run().trace));
  }
  static void TearDownTestSuite() {
    genuine_.reset();
    escapes_.reset();
    files_.reset();
    dir_.reset();
  }

  static const test::RunFiles& run() { return *files_; }
  static Prefix prefix();  // (below)
  static ReplayFindings replay(const RunTrace& trace, std::uint64_t seed = 1) {
    return replay_trace(run().prepared, run().funnel, ControlLaw::kCorrected, seed, trace, *escapes_);
  }
  // A field row well inside the first field phase (before the first planner call).
  static std::size_t field_row() {
    const std::size_t row = escapes_->empty() ? run().trace.t.size() / 2 : escapes_->front().call_row / 2;
    EXPECT_EQ(run().trace.phase[row], trace_columns::kField);
    return row;
  }

  static std::unique_ptr<test::TempDir> dir_;
  static std::unique_ptr<test::RunFiles> files_;
  static std::unique_ptr<std::vector<ReplayEscape>> escapes_;
  static std::unique_ptr<ReplayFindings> genuine_;
};
std::unique_ptr<test::TempDir> TraceReplay::dir_;
std::unique_ptr<test::RunFiles> TraceReplay::files_;
std::unique_ptr<std::vector<ReplayEscape>> TraceReplay::escapes_;
std::unique_ptr<ReplayFindings> TraceReplay::genuine_;

TEST_F(TraceReplay, AGenuineTraceReplaysWithNoViolation) {
  ASSERT_FALSE(escapes_->empty()) << "the run is expected to have escapes, so that escape steps are replayed";
  const ReplayFindings& f = *genuine_;
  EXPECT_TRUE(f.monitors.clean()) << f.monitors.violations() << " monitor violations";
  EXPECT_TRUE(f.events.empty());
  EXPECT_EQ(f.workspace_violations, 0U) << f.first_workspace_violation;
  EXPECT_EQ(f.undefined_steps, 0U);
  EXPECT_GT(f.min_barrier_margin, 0.0);
  EXPECT_GT(f.monitors.min_clearance_obstacle_m, 0.0);
  EXPECT_GT(f.monitors.min_clearance_obstacle_between_m, 0.0);
  EXPECT_GT(f.monitors.min_clearance_robot_between_m, 0.0);
  EXPECT_LT(f.monitors.min_funnel_margin_m, 1e299);  // (escape rows were replayed)
  // Every step replayed, each in the phase it ran in.
  const std::size_t steps = run().trace.t.size() - 1;
  EXPECT_EQ(f.position.steps.size(), steps);
  EXPECT_EQ(f.velocity_field.steps.size() + f.velocity_escape.steps.size(), steps);
  EXPECT_FALSE(f.velocity_escape.steps.empty());
  // The replay finds what the run's own monitors found (the summary's exact row minima).
  EXPECT_EQ(f.monitors.min_clearance_obstacle_m, run().summary.monitors.min_clearance_obstacle_m);
  EXPECT_EQ(f.monitors.min_clearance_robot_m, run().summary.monitors.min_clearance_robot_m);
  ASSERT_FALSE(f.lyapunov.empty());
  EXPECT_TRUE(f.lyapunov.front().phase_start);
}

TEST_F(TraceReplay, ATeleportedRobotLeavesAPositionDefectFarAboveAGenuineStep) {
  RunTrace trace = run().trace;
  const std::size_t row = field_row();
  trace.x[row][1].x() += 0.5;
  const ReplayFindings f = replay(trace);
  EXPECT_GT(f.position.max, 1e3 * genuine_->position.max);
  EXPECT_TRUE(f.position.row == row || f.position.row == row + 1)
      << "largest at row " << f.position.row << ", teleport at " << row;
}

TEST_F(TraceReplay, AnotherSeedsDisturbanceLeavesLargerVelocityDefectsThanTheRunsOwn) {
  const ReplayFindings other = replay(run().trace, 2);
  // The bulk of the steps, not a few: the median and the 90% quantile of the field steps.
  EXPECT_GT(other.velocity_field.quantile(0.5), 10.0 * genuine_->velocity_field.quantile(0.5));
  EXPECT_GT(other.velocity_field.quantile(0.9), 10.0 * genuine_->velocity_field.quantile(0.9));
  EXPECT_GT(other.velocity_escape.quantile(0.5), genuine_->velocity_escape.quantile(0.5));
}

TEST_F(TraceReplay, ADiscOutsideTheWorkspaceAtOneRowIsAWorkspaceViolation) {
  RunTrace trace = run().trace;
  const std::size_t row = field_row();
  const Box& workspace = run().prepared.world.workspace;
  const double radius = run().prepared.scene.robots[2].radius_m;
  trace.x[row][2].y() = workspace.max.y() - 0.5 * radius;  // (its centre inside, its disc across the edge)
  const ReplayFindings f = replay(trace);
  EXPECT_EQ(f.workspace_violations, 1U);
  EXPECT_NE(f.first_workspace_violation.find("robot 2"), std::string::npos) << f.first_workspace_violation;
  EXPECT_NE(f.first_workspace_violation.find("leaves the workspace"), std::string::npos) << f.first_workspace_violation;
}

// The closed-loop proof (analysis/src/trace_faithfulness.hpp, claim closed_loop.solution of `certnav check`) on the
// same run: the field phases are proven within δ on nearly all of their time; the same rows claimed for another seed,
// or with a robot moved by 1 cm at one row, are proven to need forces far beyond the seed's; rows inserted on the
// interpolant leave what is proven as it was. The trace's rows through its first escape and 1500 field rows after it,
// with the escapes among them: the proof of the whole run takes minutes under the sanitizers.
struct Prefix {
  RunTrace trace;
  std::vector<ReplayEscape> escapes;
};
Prefix prefix_of(const RunTrace& trace, const std::vector<ReplayEscape>& escapes) {
  std::size_t rows = std::min(trace.t.size(), (escapes.empty() ? 0 : escapes.front().last_row) + 1500);
  for (const ReplayEscape& e : escapes) {
    if (e.call_row < rows && rows <= e.last_row) rows = e.call_row + 1;  // (no escape cut in two)
  }
  Prefix p;
  p.trace.t.assign(trace.t.begin(), trace.t.begin() + static_cast<std::ptrdiff_t>(rows));
  p.trace.phase.assign(trace.phase.begin(), trace.phase.begin() + static_cast<std::ptrdiff_t>(rows));
  p.trace.x.assign(trace.x.begin(), trace.x.begin() + static_cast<std::ptrdiff_t>(rows));
  p.trace.v.assign(trace.v.begin(), trace.v.begin() + static_cast<std::ptrdiff_t>(rows));
  for (const ReplayEscape& e : escapes) {
    if (e.last_row < rows) p.escapes.push_back(e);
  }
  return p;
}

Prefix TraceReplay::prefix() { return prefix_of(run().trace, *escapes_); }

// What closed_loop.solution asks of the findings (analysis/src/run_check.cpp, check_solution).
bool proven_solution(const FaithfulnessFindings& f) {
  return f.ran && f.field.proven == f.field.intervals && f.escape.proven == f.escape.intervals &&
         f.row_deviation_m <= FaithfulnessBounds::kRowDeviation_m &&
         f.row_deviation_m_s <= FaithfulnessBounds::kRowDeviation_m_s;
}

TEST_F(TraceReplay, TheClosedLoopProofCoversAGenuineRunsFieldAndNotAnotherSeeds) {
  const Prefix base = prefix();
  const auto share = [](const PhaseProof& p) { return p.proven_s / p.span_s; };
  const FaithfulnessFindings genuine =
      prove_faithful(run().prepared, run().funnel, ControlLaw::kCorrected, 1, base.trace, base.escapes);
  EXPECT_TRUE(genuine.ran);
  EXPECT_EQ(genuine.field.proven, genuine.field.intervals);  // every instant of every phase: the claim holds
  EXPECT_EQ(genuine.escape.proven, genuine.escape.intervals);
  EXPECT_GT(genuine.escape.intervals, 0U);
  EXPECT_LE(genuine.row_deviation_m, FaithfulnessBounds::kRowDeviation_m);
  EXPECT_LE(genuine.row_deviation_m_s, FaithfulnessBounds::kRowDeviation_m_s);
  EXPECT_LT(genuine.field.largest_lower, FaithfulnessBounds::kDefectField_m_s2);
  const FaithfulnessFindings other =
      prove_faithful(run().prepared, run().funnel, ControlLaw::kCorrected, 2, base.trace, base.escapes);
  // (the seeds' disturbances differ by about A‖v‖ ≈ 0.1 m/s² at walking speed: the swap is refuted once the
  // robots move, and the proof stops there)
  EXPECT_TRUE(proven_solution(genuine));
  EXPECT_TRUE(std::isinf(genuine.refuted_at_s));
  EXPECT_FALSE(proven_solution(other));
  EXPECT_LT(other.refuted_at_s, base.trace.t.back());
  // (refuted by a piece not proven or by rows off X, which follows the seed's own closed loop)
  EXPECT_TRUE(share(other.field) < 1.0 || other.row_deviation_m > FaithfulnessBounds::kRowDeviation_m);

  RunTrace moved = base.trace;
  moved.x[field_row()][0].x() += 0.01;
  const FaithfulnessFindings teleport =
      prove_faithful(run().prepared, run().funnel, ControlLaw::kCorrected, 1, moved, base.escapes);
  // (a row between knots off X by the move, or a knot whose interval needs a huge force)
  EXPECT_TRUE(teleport.row_deviation_m > 5e-3 || teleport.field.largest_lower > 1.0)
      << teleport.row_deviation_m << " m, " << teleport.field.largest_lower << " m/s^2";
  EXPECT_LT(genuine.row_deviation_m, 1e-3);
  EXPECT_FALSE(proven_solution(teleport));
}

// The proof in chunks, on one thread or several: the same findings to the bit; and in shorter chunks (some
// begin where X is off the rows, and are proven again from there), the same verdict.
TEST_F(TraceReplay, TheClosedLoopProofFindsTheSameOnAnyNumberOfThreads) {
  const Prefix base = prefix();
  const auto same = [](const FaithfulnessFindings& a, const FaithfulnessFindings& b) {
    for (auto [p, q] : {std::pair{&a.field, &b.field}, {&a.escape, &b.escape}}) {
      EXPECT_EQ(p->intervals, q->intervals);
      EXPECT_EQ(p->proven, q->proven);
      EXPECT_EQ(p->span_s, q->span_s);
      EXPECT_EQ(p->proven_s, q->proven_s);
      EXPECT_EQ(p->pieces, q->pieces);
      EXPECT_EQ(p->admissible_share, q->admissible_share);
      EXPECT_EQ(p->lambda_star, q->lambda_star);
      EXPECT_EQ(p->largest_lower, q->largest_lower);
    }
    EXPECT_EQ(a.row_deviation_m, b.row_deviation_m);
    EXPECT_EQ(a.row_deviation_m_s, b.row_deviation_m_s);
    EXPECT_EQ(a.cubic_distance_m, b.cubic_distance_m);
  };
  const auto prove = [&](unsigned threads, std::size_t chunk) {
    return prove_faithful(run().prepared, run().funnel, ControlLaw::kCorrected, 1, base.trace, base.escapes, 0.0,
                          threads, chunk);
  };
  const FaithfulnessFindings one = prove(1, FaithfulnessBounds::kChunkKnots);
  same(one, prove(3, FaithfulnessBounds::kChunkKnots));
  EXPECT_TRUE(proven_solution(one));
  // (chunks of 1: some begin off the rows and are proven again whole; of 3: some are resumed, on the rows again,
  // from the proof from the rows)
  for (const std::size_t chunk : {1U, 3U}) {
    const FaithfulnessFindings fine = prove(1, chunk);
    same(fine, prove(2, chunk));
    EXPECT_TRUE(proven_solution(fine));
    EXPECT_EQ(fine.field.intervals, one.field.intervals);
    EXPECT_NEAR(fine.field.span_s, one.field.span_s, 1e-9);
  }
}

// The safety claims hold of X through E, a bound of X's distance from the cubic through each step's rows
// (run_check.cpp): at a row the cubic is the row, so E is at least the rows' distance from X; and a velocity
// forged at one row, within the rows' bound, bends the cubics beside it, which E must see (or the proof fails).
TEST_F(TraceReplay, TheCubicsDistanceFromXCoversTheRowsAndSeesAForgedVelocity) {
  const Prefix base = prefix();
  const FaithfulnessFindings genuine =
      prove_faithful(run().prepared, run().funnel, ControlLaw::kCorrected, 1, base.trace, base.escapes);
  ASSERT_TRUE(proven_solution(genuine));
  EXPECT_GE(genuine.cubic_distance_m, genuine.row_deviation_m);
  EXPECT_LT(genuine.cubic_distance_m, 1e-4);
  // (the row that ends the longest step of the first field phase: the bend grows with the step)
  std::size_t row = 1;
  for (std::size_t k = 2; k < field_row(); ++k) {
    if (base.trace.t[k] - base.trace.t[k - 1] > base.trace.t[row] - base.trace.t[row - 1]) row = k;
  }
  RunTrace forged = base.trace;
  forged.v[row][0] += Vec2(8e-4, 0.0);
  const FaithfulnessFindings f =
      prove_faithful(run().prepared, run().funnel, ControlLaw::kCorrected, 1, forged, base.escapes);
  // How far the forged cubics beside the row lie from the genuine ones (sampled: a lower bound of it).
  double bent = 0.0;
  for (std::size_t k : {row, row + 1}) {
    const StepCubic g = step_cubic(base.trace.t[k - 1], base.trace.x[k - 1], base.trace.v[k - 1], base.trace.t[k],
                                   base.trace.x[k], base.trace.v[k]);
    const StepCubic h =
        step_cubic(forged.t[k - 1], forged.x[k - 1], forged.v[k - 1], forged.t[k], forged.x[k], forged.v[k]);
    for (int j = 0; j <= 100; ++j) {
      const double s = (base.trace.t[k - 1] - base.trace.t[k]) * (1.0 - j / 100.0);
      const auto at = [&](const StepCubic& c) { return c.x[0] + s * (c.v[0] + s * (c.c2[0] + s * c.c3[0])); };
      bent = std::max(bent, (at(h) - at(g)).norm());
    }
  }
  ASSERT_GT(bent, 10.0 * genuine.cubic_distance_m) << "the forgery must bend the cubic more than E";
  if (proven_solution(f)) {
    EXPECT_GE(f.cubic_distance_m, bent - genuine.cubic_distance_m);
  }
}

// The first field phase alone (the rows before the first planner call), robot 0 pushed from a field row on by
// a constant force of `force` m/s² along x, every row after the push's start followed by ten rows 1e-9 s apart
// on its own line (fillers that would shrink any per-step defect toward zero).
RunTrace pushed_and_diluted(const RunTrace& trace, std::size_t from, std::size_t end, double force) {
  RunTrace out;
  for (std::size_t k = 0; k < end; ++k) {
    std::vector<Vec2> x = trace.x[k], v = trace.v[k];
    if (k >= from) {
      const double tau = trace.t[k] - trace.t[from];
      x[0].x() += 0.5 * force * tau * tau;
      v[0].x() += force * tau;
    }
    out.t.push_back(trace.t[k]);
    out.phase.push_back(trace.phase[k]);
    out.x.push_back(x);
    out.v.push_back(v);
    for (int m = 1; k >= from && k + 1 < end && m <= 10; ++m) {
      std::vector<Vec2> xm = x;
      for (std::size_t i = 0; i < xm.size(); ++i) xm[i] += v[i] * (1e-9 * m);
      out.t.push_back(trace.t[k] + 1e-9 * m);
      out.phase.push_back(trace.phase[k]);
      out.x.push_back(xm);
      out.v.push_back(v);
    }
  }
  return out;
}

TEST_F(TraceReplay, AForceAboveTheBoundFailsTheProofHoweverTheRowsAreDiluted) {
  ASSERT_FALSE(escapes_->empty());
  const std::size_t end = escapes_->front().call_row;
  const auto prove = [&](const RunTrace& trace) {
    return prove_faithful(run().prepared, run().funnel, ControlLaw::kCorrected, 1, trace, {});
  };
  const RunTrace genuine = pushed_and_diluted(run().trace, end, end, 0.0);  // (the rows as they are)
  EXPECT_TRUE(proven_solution(prove(genuine)));
  // 3 mm/s² (three times the field's δ) for the rest of the phase, diluted; and 1.3 mm/s², not diluted
  const FaithfulnessFindings strong = prove(pushed_and_diluted(run().trace, field_row(), end, 3e-3));
  EXPECT_FALSE(proven_solution(strong));
  EXPECT_GT(strong.field.unproven_lower + strong.row_deviation_m, 0.0);
  RunTrace drift = pushed_and_diluted(run().trace, field_row(), end, 1.3e-3);
  EXPECT_FALSE(proven_solution(prove(drift)));
}

TEST_F(TraceReplay, RowsInsertedOnTheInterpolantChangeNothingTheProofSays) {
  const Prefix base = prefix();
  // One row halfway through every step of the first field phase, on the quintic of its two rows (the
  // accelerations recomputed as the proof does): knots stay where they were or move to equally good rows.
  const FaithfulnessFindings genuine =
      prove_faithful(run().prepared, run().funnel, ControlLaw::kCorrected, 1, base.trace, base.escapes);
  const std::size_t end = field_row();
  RunTrace dense;
  const auto copy_row = [&](std::size_t k) {
    dense.t.push_back(base.trace.t[k]);
    dense.phase.push_back(base.trace.phase[k]);
    dense.x.push_back(base.trace.x[k]);
    dense.v.push_back(base.trace.v[k]);
  };
  const Parameters& p = run().prepared.scene.parameters;
  const FieldPolicy policy(p.field, run().prepared.radii(), run().prepared.goals(), run().prepared.cover.discs);
  const Disturbance disturbance(p.disturbance, base.trace.x[0].size(), 1);
  ClosedLoop loop(policy, disturbance, ControlLaw::kCorrected, p, run().prepared.goals(), run().funnel.rho_m);
  const auto knot = [&](std::size_t k) {
    return Knot{base.trace.t[k],
                base.trace.x[k],
                base.trace.v[k],
                loop.accelerations(base.trace.t[k], base.trace.x[k], base.trace.v[k]),
                {}};
  };
  for (std::size_t k = 0; k < end; ++k) {
    copy_row(k);
    const Knot a = knot(k), b = knot(k + 1);
    const double t = 0.5 * (a.t + b.t);
    const QuinticState on = quintic_hermite(a, b, t);
    dense.t.push_back(t);
    dense.phase.push_back(base.trace.phase[k]);
    dense.x.push_back(on.x);
    dense.v.push_back(on.v);
  }
  std::vector<ReplayEscape> shifted = base.escapes;
  for (ReplayEscape& e : shifted) {
    e.call_row += end;
    e.last_row += end;
  }
  for (std::size_t k = end; k < base.trace.t.size(); ++k) copy_row(k);
  const FaithfulnessFindings inserted =
      prove_faithful(run().prepared, run().funnel, ControlLaw::kCorrected, 1, dense, shifted);
  EXPECT_NEAR(inserted.field.proven_s / inserted.field.span_s, genuine.field.proven_s / genuine.field.span_s, 0.005);
  EXPECT_NEAR(inserted.escape.proven_s, genuine.escape.proven_s, 1e-9);
}

}  // namespace
}  // namespace certnav
