#pragma once
// `certnav check`'s claim closed_loop.solution: the proof that the trajectory is a solution of the recorded
// closed loop (DESIGN §4). Knots are chosen among the rows by their times alone, X is the quintic Hermite
// through the knots (positions and velocities, accelerations recomputed from the scene's closed loop), and
// over every piece lib's DefectProver bounds, with interval arithmetic at every instant, the defect
// e = Ẍ − g·u(X, Ẋ, t) − f_seed(t, Ẋ): X is an exact solution of paper eq. (1) with the disturbance
// f* = f_seed + e. Where the quintic through two rows is not proven, X follows the checker's own reference
// flow (reference_flow.hpp) instead. The rows are compared with X.

#include "certnav/analysis/run_trace.hpp"
#include "certnav/lib/closed_loop.hpp"
#include "certnav/lib/prepared_scene.hpp"
#include "trace_replay.hpp"

#include <cstdint>
#include <limits>
#include <vector>

namespace certnav {

/// \brief The checker's constants (never read from the scene or the run).
struct FaithfulnessBounds {
  /// δ [m/s²] to prove everywhere, ‖f* − f_seed‖_∞ ≤ δ, in field phases and in escapes. What the rows allow:
  /// at the integrator's rtol of 1e-8 a row of a map 10–100 m from its origin is up to ~1e-7 m off the
  /// true solution, ~6ε/h² ≈ 2e-4 m/s² of acceleration over a 0.05 s interval; PPC in millimetre funnels
  /// moves on millisecond time scales, where the rows' error over a step is larger still. Both are far
  /// below a seed's disturbance (A‖v‖: ~0.1 m/s² at walking speed) and below a shift of the certified path
  /// (a 1 mm tracking error asks for ~1e2 m/s² of PPC).
  static constexpr double kDefectField_m_s2 = 1e-3;
  static constexpr double kDefectEscape_m_s2 = 1e-2;
  /// Knots are rows at least this far apart in time, except where a phase begins or ends [s].
  static constexpr double kKnotSpacing_s = 0.05;
  /// An interval not proven is halved, at most this many times, at knots the reference flow proposes
  /// (reference_flow.hpp): 16 halvings cut 0.05 s into pieces of 0.8 µs. Where a robot is pressed against a
  /// barrier (Stata's basement, 15 robots) the solution turns within ~50 µs, and a quintic through flow
  /// states that far apart still misses it by ~1e-3 m/s²; its defect falls as h⁴, so deeper halving is cheap.
  static constexpr int kFlowDepth = 16;
  /// Where the law switches branch inside a piece (a neighbour or disc crossing its sensing range: the
  /// barrier's β is C², so u is only C⁰ in time there and a quintic misses the solution by about u''s jump ×
  /// the piece), the piece is cut at the crossing instead of its middle, its time found by this many
  /// steps of regula falsi on the flow (at most; it stops where the bracket is 1e-12 s wide).
  static constexpr int kCrossingSteps = 50;
  /// A crossing this close to a knot is not cut at [s]. The knots the flow gives are not rounded to doubles
  /// (Knot::x_lo), but their velocities are: ~1e-16 m/s, ~1e-16/h of acceleration over a piece of h.
  static constexpr double kShortestFlowPiece_s = 1e-9;
  /// Where X has left the rows, it comes back to the last row within this time [s]: a correction of ε over H
  /// needs ~6ε/H² of force, and where the rows are ~1e-6 m off (maps ~100 m from their origin) that is below
  /// δ only over a few tenths of a second.
  static constexpr double kAnchorSpan_s = 0.5;
  /// Every row within this distance and this speed of X [m, m/s]. What genuine rows need: their integration
  /// error is ~1e-7 m (rtol 1e-8 times coordinates of 10–100 m), and where the law is stiff X follows the
  /// reference flow on its own and comes back to the rows from up to ~2e-6 m away. Far below the clearances a
  /// run's claims rest on (millimetres), and far below what another seed, no disturbance or an extra force
  /// moves a robot by over a run (centimetres to metres).
  static constexpr double kRowDeviation_m = 1e-5;
  static constexpr double kRowDeviation_m_s = 1e-3;
  /// Windows (intervals not proven) whose bound is tightened by further cutting, per phase kind and proof segment
  /// (the proof stops at the next knot after a window: what it tightens is the first refutation's).
  static constexpr std::size_t kTightenedWindows = 200;
  /// Knot intervals proven as one chunk, each chunk from its first row and on a thread of its own (~2 s).
  static constexpr std::size_t kChunkKnots = 40;
};

/// \brief What the proof found over the field phases or over the escapes.
struct PhaseProof {
  std::size_t intervals = 0;      ///< knot intervals
  std::size_t proven = 0;         ///< intervals with the defect proven ≤ δ
  double span_s = 0.0;            ///< time the knot intervals span
  double proven_s = 0.0;          ///< time of the intervals proven
  std::size_t switching = 0;      ///< intervals not proven where the law switches branch (sensing range, waypoint)
  double largest_lower = 0.0;     ///< the largest proven lower bound of an interval at least kKnotSpacing_s long
  double admissible_share = 0.0;  ///< share of robot-time where ‖f*_i‖ ≤ λ‖Ẋ_i‖ is proven
  double lambda_star = 0.0;       ///< λ* while moving (DefectEnclosure::lambda_star), over the proven intervals
  double unproven_lower = 0.0;    ///< the largest proven lower bound of an interval not proven
  double window_bound = 0.0;      ///< the largest bound of a window (tightened: within 2× its lower bound)
  double window_impulse = 0.0;    ///< Σ over the windows of bound × duration [m/s]
  std::size_t pieces = 0;         ///< pieces the proof cut the intervals into
};

struct FaithfulnessFindings {
  bool ran = false;  ///< false when the rows' times do not increase (nothing is proven of such a trace)
  PhaseProof field, escape;
  /// Where the proof stopped, its claim failed (a piece not proven, a row off X): the knot it had reached [s];
  /// infinite when it went through. What follows is not examined.
  double refuted_at_s = std::numeric_limits<double>::infinity();
  double row_deviation_m = 0.0;    ///< the largest distance of a row between knots from X
  double row_deviation_m_s = 0.0;  ///< the largest speed difference of such a row
  /// A rigorous upper bound of ‖X_i(t) − H_i(t)‖ over every robot and every instant of the steps examined, H
  /// the cubic through each step's rows that the replay proves the clearances on (lib's StepCubic): X's
  /// clearance to the obstacles is at least H's less this, and to another robot at least H's less twice this.
  double cubic_distance_m = 0.0;
};

/// \param from_s where the proof starts (0: at the first row): at the first knot at or after it, from the row
/// there; what lies before is not examined. \param threads how many threads prove at once (the findings are
/// the same for any number). \param chunk_knots knot intervals per chunk (FaithfulnessBounds::kChunkKnots).
FaithfulnessFindings prove_faithful(const PreparedScene& prepared, const Funnel& funnel, ControlLaw law,
                                    std::uint64_t seed, const RunTrace& trace, const std::vector<ReplayEscape>& escapes,
                                    double from_s = 0.0, unsigned threads = 1,
                                    std::size_t chunk_knots = FaithfulnessBounds::kChunkKnots);

}  // namespace certnav
