#pragma once
// The proof over one trace, the class behind ChunkProver (trace_proof.hpp): the chunk loop and its bookkeeping
// in trace_proof.cpp, X along the reference flow where the quintic through the rows is not proven in
// trace_proof_flow.cpp. Private to the analysis module.

#include "trace_proof.hpp"

#include "sensing_margins.hpp"

#include "certnav/lib/defect_enclosure.hpp"
#include "certnav/lib/disturbance.hpp"

#include <cstddef>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

namespace certnav::detail {

// One piece of X between two knots, with what the prover found over it.
struct ProvenPiece {
  Knot left, right;
  DefectEnclosure enclosure;
};

// A chain of pieces from one knot to another, and how much of its time is not proven.
struct Chain {
  std::vector<ProvenPiece> pieces;
  double unproven_s = 0.0;
};

// The proof over one trace: the closed loop (for the knots' accelerations and the reference flow) and the
// prover, one phase at a time. X runs through the rows' knots wherever the quintic through two of them is
// proven; where it is not, X follows the reference flow (reference_flow.hpp) from the knot before, either
// re-anchored to the next row by a correction spread over the whole interval or, where even that costs more
// than δ (the law is stiff there: a correction c needs about L·c of force), on its own, to be re-anchored at a
// later row. The rows are compared with X wherever X leaves them.
class TraceProof {
 public:
  TraceProof(const PreparedScene& prepared, const Funnel& funnel, ControlLaw law, std::uint64_t seed,
             const RunTrace& trace)
      : trace_(trace),
        n_(prepared.scene.robots.size()),
        policy_(prepared.scene.parameters.field, prepared.radii(), prepared.goals(), prepared.cover.discs),
        sensing_(policy_),
        disturbance_(prepared.scene.parameters.disturbance, n_, seed),
        loop_(policy_, disturbance_, law, prepared.scene.parameters, prepared.goals(), funnel.rho_m),
        prover_(policy_, law, disturbance_, prepared.scene.parameters, funnel.rho_m),
        flow_(loop_) {}
  // (its members refer to each other: never copied nor moved)
  TraceProof(const TraceProof&) = delete;
  TraceProof& operator=(const TraceProof&) = delete;

  // Knot intervals by time, from knot `first` to knot `last` of a phase, X starting at the row there or where
  // `start` left it. Cutting cannot help a forgery: X still meets the law's acceleration at every knot, the rows
  // are compared with X, and a trajectory off the closed loop needs the same force over however short an
  // interval.
  // `resume`: knots where the proof stops once X is on the rows there (a proof from that row is known).
  ChunkProof prove(const Phase& phase, const std::vector<std::size_t>& knots, std::size_t first, std::size_t last,
                   const ChunkStart& start, const std::function<bool(std::size_t)>& resume);

 private:
  // A knot of X made from the flow's state at a time (with the accelerations or without).
  using KnotOfFlow = std::function<Knot(double, const FlowState&, bool)>;

  // The closed loop and the flow's pull of the phase (once per phase: an escape's path is copied).
  void enter(const Phase& phase);

  // The flow's pull towards the rows (RowPull): critically damped at this rate, and saturated at this share
  // of δ, so that the rest of δ is left to the quintic's own misfit.
  static constexpr double kPullRate_rad_s = 100.0;
  static constexpr double kPullShare = 0.25;

  static double delta(const Phase& phase) {
    return phase.escape ? FaithfulnessBounds::kDefectEscape_m_s2 : FaithfulnessBounds::kDefectField_m_s2;
  }
  static bool proven(const Phase& phase, const DefectEnclosure& e) { return e.bound <= delta(phase); }

  DefectEnclosure enclose(const Phase& phase, const Knot& a, const Knot& b, bool tighten) const {
    const int depth = tighten ? 14 : 10;
    return phase.escape ? prover_.escape(a, b, phase.escape->motion, delta(phase), depth, tighten)
                        : prover_.field(a, b, delta(phase), depth, tighten);
  }

  // The row's positions and velocities, its accelerations from the closed loop of the phase.
  Knot knot_at(std::size_t row) { return knot_of(trace_.t[row], {trace_.x[row], trace_.v[row], {}}); }
  // (without `accelerations`, the knot's positions and velocities alone: where only a margin is wanted)
  Knot knot_of(double t, const FlowState& s, bool accelerations = true) {
    return {t, s.x, s.v, accelerations ? loop_.accelerations(t, s.x, s.v) : std::vector<Vec2>{}, s.x_lo};
  }

  // The robots of a chain's pieces whose defects are not proven, added to `group` (ascending).
  void add_unproven(const Phase& phase, const Chain& chain, std::vector<std::size_t>& group) const;

  // on_flow with the flow integrating `group` alone, the other robots on the quintic through `at` and `row`:
  // where time is left unproven, again with the robots left unproven outside the group added to it, and
  // last with every robot (a robot of the group may be held by another's quintic).
  Chain on_flow_of(const Phase& phase, const std::vector<std::size_t>& knots, std::size_t j, const Knot& at,
                   const Knot& row, std::vector<std::size_t>& group, bool& anchored, std::size_t& to);

  // X from knot `at` to the next knot's row along the reference flow y from `at`. First re-anchored there:
  // X = y + c with the quintic c = 0 at t_a and c = row − y at t_b (the knot there is the row itself), so
  // that the rows' error is spread over the whole interval, ~6ε/h², instead of over each piece. Where X has
  // already left the rows and that fails, re-anchored to the last knot within kAnchorSpan_s instead (`to`),
  // so that the way back is spread over a longer time (~6ε/H²): an integration of up to ten intervals that
  // seldom succeeds where the near one failed, so after each failure it waits twice as many knots as before.
  // Failing both (or where the flow cannot be followed), whichever of the near re-anchoring and y alone
  // leaves less time unproven, `anchored` telling which.
  Chain on_flow(const Phase& phase, const std::vector<std::size_t>& knots, std::size_t j, const Knot& at,
                const Knot& row, bool& anchored, std::size_t& to);

  // X = y + c from `at` to `row`, y the flow from `at` (`end` its state at row's time) and c the quintic
  // from 0 at t_a to row − y at t_b.
  Chain anchored_on_flow(const Phase& phase, const Knot& at, const Knot& row, const FlowState& end);

  // The piece [left, right] of X cut in halves where it is not proven, down to kFlowDepth times, at the knots
  // `knot` makes of the flow's states (y_right: the flow's state at right's time): at a sensing-range
  // crossing or an escape's waypoint where the law switches branch inside a piece, else at its middle. With
  // `stop_when_proven_above` it is given up, unfinished and infinitely unproven, at the first piece proven to
  // need more than δ without a switch: a re-anchoring's correction is smooth, and no cut removes its force.
  //
  // The pieces are proven in time order, each from the state the one before ended in and to a state
  // integrated from its own start. Two integrations of the same flow agree only to the integrator's
  // tolerance ε, and a quintic through states that far apart needs ~6ε/h² of force over a piece of length h:
  // a kilonewton per kilogram at ε = 1e-13 m and h = 40 ns, where two sensing crossings lie close together.
  Chain cut_on_flow(const Phase& phase, const Knot& left, const Knot& right, const FlowState& y_right,
                    const KnotOfFlow& knot, bool stop_when_proven_above);

  // The first of an escape's waypoint times (where x_d's jerk jumps, and PPC's u' with it) strictly inside
  // (t_a, t_b), at least kShortestFlowPiece_s from both.
  static std::optional<double> waypoint_in(const Phase& phase, double t_a, double t_b);

  // Where a neighbour or a disc crosses its sensing range between two knots of X (the first such margin
  // d − s̲ that changes sign), its time, found by bisection on `knot` of the flow, with the flow's state
  // there: a knot at the crossing leaves each side smooth. None when no margin changes sign between them
  // (or the flow cannot be followed).
  std::optional<std::pair<double, FlowState>> crossing(const Knot& left, const Knot& right, const FlowState& y_left,
                                                       const KnotOfFlow& knot);

  void record(const Phase& phase, const Knot& a, const Knot& b, const DefectEnclosure& e);

  // The rows after `first` up to `last` (whose knot X may have left), against X's pieces over them; and the
  // cubic through each step's rows against the pieces over the step.
  void rows_on_x(std::size_t first, std::size_t last, const std::vector<ProvenPiece>& pieces);

  const RunTrace& trace_;
  std::size_t n_;
  FieldPolicy policy_;
  SensingMargins sensing_;
  Disturbance disturbance_;
  ClosedLoop loop_;
  DefectProver prover_;
  ReferenceFlow flow_;
  // While X is off the rows: knots to wait before re-anchoring to a far row is tried again, and the wait set
  // after the last failure.
  std::size_t far_wait_ = 0, far_backoff_ = 0;
  // The robots X has left the rows with at the last knot (those the flow integrated on its own); none where X is
  // on the rows there.
  std::vector<std::size_t> off_rows_;
  std::size_t last_knot_ = 0;       // the chunk's last knot: a far row lies no farther
  const Phase* entered_ = nullptr;  // the phase the closed loop is set for
  // The claim has failed (a piece not proven, a row off X): the proof stops at the next knot.
  bool refuted_ = false;
  std::vector<ProofSegment>* segments_ = nullptr;  // of the chunk being proven: its findings go to the last
};

}  // namespace certnav::detail
