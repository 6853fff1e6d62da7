#include "trace_proof.hpp"

#include "sensing_margins.hpp"

#include "certnav/lib/defect_enclosure.hpp"
#include "certnav/lib/disturbance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>

namespace certnav {

std::vector<Phase> phases_of(const RunTrace& trace, const std::vector<ReplayEscape>& escapes) {
  std::vector<Phase> out;
  std::size_t start = 0;
  for (const ReplayEscape& e : escapes) {
    if (e.call_row > start) out.push_back({start, e.call_row, nullptr});
    out.push_back({e.call_row, e.last_row, &e});
    start = e.last_row;
  }
  if (trace.t.size() > start + 1) out.push_back({start, trace.t.size() - 1, nullptr});
  return out;
}

std::vector<std::size_t> knots_of(const RunTrace& trace, const Phase& phase) {
  constexpr double spacing = FaithfulnessBounds::kKnotSpacing_s;
  std::vector<std::size_t> knots{phase.first};
  const double end = trace.t[phase.last];
  for (std::size_t k = phase.first + 1; k < phase.last; ++k) {
    if (trace.t[k] - trace.t[knots.back()] >= spacing && end - trace.t[k] >= spacing) knots.push_back(k);
  }
  knots.push_back(phase.last);
  return knots;
}

namespace {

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
  template <typename Resume>
  ChunkProof prove(const Phase& phase, const std::vector<std::size_t>& knots, std::size_t first, std::size_t last,
                   const ChunkStart& start, const Resume& resume) {
    enter(phase);
    ChunkProof out;
    segments_ = &out.segments;
    out.segments.push_back({first, {}, {0.0, 0.0}});
    refuted_ = false;
    far_wait_ = far_backoff_ = 0;
    last_knot_ = last;
    off_rows_ = start.off_rows;
    // X's state at the first row: the row itself, or the flow's carried across from the chunk before (its
    // acceleration under this phase's law).
    Knot at = start.carried ? knot_of(trace_.t[knots[first]], *start.carried) : knot_at(knots[first]);
    for (std::size_t j = first + 1; j <= last && !refuted_;) {
      if (off_rows_.empty() && j - 1 > first) {  // (X on the rows at knot j − 1: a segment begins)
        if (resume(j - 1)) {
          out.resumed_at = j - 1;
          break;
        }
        out.segments.push_back({j - 1, {}, {0.0, 0.0}});
      }
      // X's quintic through `at` and the next row for every robot; where that is not proven for some robots
      // (or X has left the rows with some), the flow for those, the others keeping to the quintic.
      const Knot next = knot_at(knots[j]);
      std::size_t to = j;
      bool anchored = true;
      Chain chain{{{at, next, enclose(phase, at, next, false)}}, 0.0};
      std::vector<std::size_t> group = off_rows_;
      add_unproven(phase, chain, group);
      if (!group.empty()) chain = on_flow_of(phase, knots, j, at, next, group, anchored, to);
      for (const ProvenPiece& piece : chain.pieces) record(phase, piece.left, piece.right, piece.enclosure);
      rows_on_x(knots[j - 1], knots[to], chain.pieces);
      at = chain.pieces.back().right;
      if (anchored || off_rows_.empty()) far_wait_ = far_backoff_ = 0;  // (a stretch off the rows begins or ends)
      off_rows_ = anchored ? std::vector<std::size_t>{} : group;
      j = to + 1;
    }
    out.refuted = refuted_;
    out.end = {off_rows_.empty() ? std::nullopt : std::optional<FlowState>(FlowState{at.x, at.v, at.x_lo}), off_rows_};
    // (the claim has failed: a forged trace costs no more than the proof of its first lie)
    if (refuted_) out.segments.back().f.refuted_at_s = at.t;
    segments_ = nullptr;
    return out;
  }

 private:
  // The closed loop and the flow's pull of the phase (once per phase: an escape's path is copied).
  void enter(const Phase& phase) {
    if (entered_ == &phase) return;
    entered_ = &phase;
    if (phase.escape) {
      loop_.begin_escape(phase.escape->motion);
    } else {
      loop_.end_escape();
    }
    flow_.pull({&trace_, kPullRate_rad_s, kPullShare * delta(phase)});
  }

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
  void add_unproven(const Phase& phase, const Chain& chain, std::vector<std::size_t>& group) const {
    for (const ProvenPiece& piece : chain.pieces) {
      const std::vector<double>& bound = piece.enclosure.robot_bound;
      for (std::size_t i = 0; i < bound.size(); ++i) {
        if (!(bound[i] <= delta(phase)) && std::find(group.begin(), group.end(), i) == group.end()) group.push_back(i);
      }
    }
    std::sort(group.begin(), group.end());
  }

  // on_flow with the flow integrating `group` alone, the other robots on the quintic through `at` and `row`:
  // where time is left unproven, again with the robots left unproven outside the group added to it, and
  // last with every robot (a robot of the group may be held by another's quintic).
  Chain on_flow_of(const Phase& phase, const std::vector<std::size_t>& knots, std::size_t j, const Knot& at,
                   const Knot& row, std::vector<std::size_t>& group, bool& anchored, std::size_t& to) {
    for (;;) {
      flow_.group(group.size() < n_ ? std::optional<FlowGroup>(FlowGroup{group, {at, row}}) : std::nullopt);
      Chain chain = on_flow(phase, knots, j, at, row, anchored, to);
      flow_.group(std::nullopt);
      if (chain.unproven_s == 0.0 || group.size() == n_) return chain;
      const std::size_t before = group.size();
      add_unproven(phase, chain, group);
      if (group.size() == before) {
        group.resize(n_);
        std::iota(group.begin(), group.end(), std::size_t{0});
      }
    }
  }

  // X from knot `at` to the next knot's row along the reference flow y from `at`. First re-anchored there:
  // X = y + c with the quintic c = 0 at t_a and c = row − y at t_b (the knot there is the row itself), so
  // that the rows' error is spread over the whole interval, ~6ε/h², instead of over each piece. Where X has
  // already left the rows and that fails, re-anchored to the last knot within kAnchorSpan_s instead (`to`),
  // so that the way back is spread over a longer time (~6ε/H²): an integration of up to ten intervals that
  // seldom succeeds where the near one failed, so after each failure it waits twice as many knots as before.
  // Failing both (or where the flow cannot be followed), whichever of the near re-anchoring and y alone
  // leaves less time unproven, `anchored` telling which.
  Chain on_flow(const Phase& phase, const std::vector<std::size_t>& knots, std::size_t j, const Knot& at,
                const Knot& row, bool& anchored, std::size_t& to) {
    anchored = true;
    const std::optional<FlowState> end = flow_.advance(at.t, {at.x, at.v, at.x_lo}, row.t);
    if (!end) {
      const DefectEnclosure e = enclose(phase, at, row, false);
      return {{{at, row, e}}, proven(phase, e) ? 0.0 : row.t - at.t};
    }
    Chain to_row = anchored_on_flow(phase, at, row, *end);
    if (to_row.unproven_s == 0.0) return to_row;
    if (!off_rows_.empty() && far_wait_-- == 0) {
      std::size_t far = j;
      while (far + 1 <= last_knot_ && trace_.t[knots[far + 1]] - at.t <= FaithfulnessBounds::kAnchorSpan_s) ++far;
      if (far != j) {
        const Knot far_row = knot_at(knots[far]);
        // (the others on the rows' quintics up to the far row)
        const std::optional<FlowGroup> near_group = flow_.grouped();
        if (near_group) {
          FlowGroup far_group{near_group->robots, {at, row}};
          for (std::size_t k = j + 1; k < far; ++k) far_group.knots.push_back(knot_at(knots[k]));
          far_group.knots.push_back(far_row);
          flow_.group(std::move(far_group));
        }
        std::optional<Chain> back;
        if (const std::optional<FlowState> far_end = flow_.advance(at.t, {at.x, at.v, at.x_lo}, far_row.t)) {
          back = anchored_on_flow(phase, at, far_row, *far_end);
        }
        flow_.group(near_group);
        if (back && back->unproven_s == 0.0) {
          to = far;
          return *back;
        }
      }
      far_backoff_ = std::max<std::size_t>(1, 2 * far_backoff_);
      far_wait_ = far_backoff_;
    }
    Chain alone = cut_on_flow(
        phase, at, knot_of(row.t, *end), *end, [&](double t, const FlowState& y, bool a) { return knot_of(t, y, a); },
        false);
    if (alone.unproven_s >= to_row.unproven_s) return to_row;
    anchored = false;
    return alone;
  }

  // X = y + c from `at` to `row`, y the flow from `at` (`end` its state at row's time) and c the quintic
  // from 0 at t_a to row − y at t_b.
  Chain anchored_on_flow(const Phase& phase, const Knot& at, const Knot& row, const FlowState& end) {
    Knot gap_at{at.t,
                std::vector<Vec2>(n_, Vec2::Zero()),
                std::vector<Vec2>(n_, Vec2::Zero()),
                std::vector<Vec2>(n_, Vec2::Zero()),
                {}};
    Knot gap_row{row.t, {}, {}, loop_.accelerations(row.t, end.x, end.v), {}};
    for (std::size_t i = 0; i < n_; ++i) {
      gap_row.x.push_back(row.x[i] - end.x[i] - (end.x_lo.empty() ? Vec2::Zero() : end.x_lo[i]));
      gap_row.v.push_back(row.v[i] - end.v[i]);
      gap_row.a[i] = row.a[i] - gap_row.a[i];
    }
    return cut_on_flow(
        phase, at, row, end,
        [&](double t, const FlowState& y, bool accelerations) {
          const QuinticState c = quintic_hermite(gap_at, gap_row, t);
          FlowState s = y;
          for (std::size_t i = 0; i < n_; ++i) {
            add_to_position(s, i, c.x[i]);
            s.v[i] += c.v[i];
          }
          return knot_of(t, s, accelerations);
        },
        true);
  }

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
  template <typename KnotOfFlow>
  Chain cut_on_flow(const Phase& phase, const Knot& left, const Knot& right, const FlowState& y_right,
                    const KnotOfFlow& knot, bool stop_when_proven_above) {
    struct Piece {
      Knot left, right;
      FlowState y_left, y_right;
      int depth;
      bool integrated;  // y_right was integrated from y_left
    };
    Chain chain;
    std::vector<Piece> todo{{left, right, {left.x, left.v, left.x_lo}, y_right, 1, true}};
    FlowState y_last;  // the flow's state where the last piece taken ends
    while (!todo.empty()) {
      Piece p = std::move(todo.back());
      todo.pop_back();
      if (!chain.pieces.empty()) {  // (the same time: the pieces tile [left, right] in order)
        p.left = chain.pieces.back().right;
        p.y_left = y_last;
      }
      if (!p.integrated) {
        if (std::optional<FlowState> y = flow_.advance(p.left.t, p.y_left, p.right.t)) {
          p.right = knot(p.right.t, *y, true);
          p.y_right = std::move(*y);
        }
      }
      const DefectEnclosure e = enclose(phase, p.left, p.right, false);
      std::optional<FlowState> y_middle;
      bool crossed = false;
      double middle = 0.5 * (p.left.t + p.right.t);
      // (a re-anchored piece proven to need more than δ without a switch of the law's branch is a real force:
      // the correction's, spread smoothly over the interval, which no cut removes)
      if (stop_when_proven_above && e.lower > delta(phase) && e.kink_bound == 0.0) {
        chain.unproven_s = std::numeric_limits<double>::infinity();  // (the chain is not finished: never taken)
        return chain;
      }
      if (!proven(phase, e) && p.depth < FaithfulnessBounds::kFlowDepth) {
        if (e.kink_bound > 0.0) {
          if (const auto at = waypoint_in(phase, p.left.t, p.right.t)) {
            middle = *at;  // (an escape's waypoint: x_d's jerk jumps there)
          } else if (const auto cross = crossing(p.left, p.right, p.y_left, knot)) {
            middle = cross->first;
            y_middle = cross->second;
            crossed = true;  // (integrated from the bisection's bracket, not from the piece's start)
          }
        }
        if (!y_middle) y_middle = flow_.advance(p.left.t, p.y_left, middle);
      }
      if (!y_middle) {
        chain.unproven_s += proven(phase, e) ? 0.0 : p.right.t - p.left.t;
        chain.pieces.push_back({std::move(p.left), std::move(p.right), e});
        y_last = std::move(p.y_right);
        continue;
      }
      Knot k = knot(middle, *y_middle, true);
      todo.push_back({k, std::move(p.right), *y_middle, std::move(p.y_right), p.depth + 1, false});
      todo.push_back(
          {std::move(p.left), std::move(k), std::move(p.y_left), std::move(*y_middle), p.depth + 1, !crossed});
    }
    return chain;
  }

  // The first of an escape's waypoint times (where x_d's jerk jumps, and PPC's u' with it) strictly inside
  // (t_a, t_b), at least kShortestFlowPiece_s from both.
  static std::optional<double> waypoint_in(const Phase& phase, double t_a, double t_b) {
    if (!phase.escape) return std::nullopt;
    const EscapeMotion& motion = phase.escape->motion;
    const double room = FaithfulnessBounds::kShortestFlowPiece_s;
    for (double boundary : motion.path.segment_times()) {
      const double t = motion.start_s + boundary;
      if (t - t_a > room && t_b - t > room) return t;
    }
    return std::nullopt;
  }

  // Where a neighbour or a disc crosses its sensing range between two knots of X (the first such margin
  // d − s̲ that changes sign), its time, found by bisection on `knot` of the flow, with the flow's state
  // there: a knot at the crossing leaves each side smooth. None when no margin changes sign between them
  // (or the flow cannot be followed).
  template <typename KnotOfFlow>
  std::optional<std::pair<double, FlowState>> crossing(const Knot& left, const Knot& right, const FlowState& y_left,
                                                       const KnotOfFlow& knot) {
    const std::vector<SensingPair> pairs = sensing_.pairs(left.x, right.x);
    const auto switching = std::find_if(pairs.begin(), pairs.end(), [&](const SensingPair& pair) {
      return (sensing_.margin(pair, left.x) < 0.0) != (sensing_.margin(pair, right.x) < 0.0);
    });
    if (switching == pairs.end()) return std::nullopt;
    // (only the time is kept: the pieces on either side are integrated again from their own starts)
    const auto found = flow_.sign_change(
        left.t, y_left, right.t,
        [&](double t, const FlowState& y) { return sensing_.margin(*switching, knot(t, y, false).x); },
        FaithfulnessBounds::kCrossingSteps);
    if (!found) return std::nullopt;
    const double lo = found->first;
    const double room = FaithfulnessBounds::kShortestFlowPiece_s;
    if (!(lo - left.t > room && right.t - lo > room)) return std::nullopt;
    return found;
  }

  void record(const Phase& phase, const Knot& a, const Knot& b, const DefectEnclosure& e) {
    ProofSegment& segment = segments_->back();
    PhaseProof& proof = phase.escape ? segment.f.escape : segment.f.field;
    const double span = b.t - a.t;
    ++proof.intervals;
    proof.pieces += e.pieces;
    proof.span_s += span;
    segment.admissible_robot_s[phase.escape ? 1 : 0] += e.admissible_robot_s;
    refuted_ = refuted_ || !proven(phase, e);
    if (proven(phase, e)) {
      ++proof.proven;
      proof.proven_s += span;
      proof.lambda_star = std::max(proof.lambda_star, e.lambda_star);
    } else {
      // A window δ cannot be proven on: its own bound, tightened to within twice what is proven there (for the
      // first kTightenedWindows of a phase kind: a forged trace has windows everywhere), and the most velocity
      // that much force carries over it.
      const bool tighten = proof.intervals - proof.proven <= FaithfulnessBounds::kTightenedWindows;
      const DefectEnclosure w = tighten ? enclose(phase, a, b, true) : e;
      proof.switching += w.kink_bound > 0.0 ? 1U : 0U;
      proof.unproven_lower = std::max(proof.unproven_lower, w.lower);
      proof.window_bound = std::max(proof.window_bound, w.bound);
      proof.window_impulse += w.bound * span;
    }
    if (span >= FaithfulnessBounds::kKnotSpacing_s && e.lower > proof.largest_lower) {
      proof.largest_lower = e.lower;
    }
  }

  // The rows after `first` up to `last` (whose knot X may have left), against X's pieces over them; and the
  // cubic through each step's rows against the pieces over the step.
  void rows_on_x(std::size_t first, std::size_t last, const std::vector<ProvenPiece>& pieces) {
    FaithfulnessFindings& f = segments_->back().f;
    std::size_t k = 0;
    for (std::size_t row = first + 1; row <= last; ++row) {
      const double t0 = trace_.t[row - 1], t1 = trace_.t[row];
      const StepCubic cubic = step_cubic(t0, trace_.x[row - 1], trace_.v[row - 1], t1, trace_.x[row], trace_.v[row]);
      for (std::size_t p = k; p < pieces.size() && pieces[p].left.t < t1; ++p) {
        const double from = std::max(t0, pieces[p].left.t), to = std::min(t1, pieces[p].right.t);
        if (from < to) {
          f.cubic_distance_m =
              std::max(f.cubic_distance_m, distance_to_cubic(pieces[p].left, pieces[p].right, from, to, cubic));
        }
      }
      while (k + 1 < pieces.size() && pieces[k].right.t < trace_.t[row]) ++k;
      const RowDeviation d =
          deviation_from_quintic(pieces[k].left, pieces[k].right, trace_.t[row], trace_.x[row], trace_.v[row]);
      f.row_deviation_m = std::max(f.row_deviation_m, d.position_m);
      f.row_deviation_m_s = std::max(f.row_deviation_m_s, d.velocity_m_s);
      refuted_ = refuted_ || d.position_m > FaithfulnessBounds::kRowDeviation_m ||
                 d.velocity_m_s > FaithfulnessBounds::kRowDeviation_m_s;
    }
  }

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

}  // namespace

// (made in place: TraceProof's members refer to each other, so it is never moved)
struct ChunkProver::Impl {
  Impl(const PreparedScene& prepared, const Funnel& funnel, ControlLaw law, std::uint64_t seed, const RunTrace& trace)
      : proof(prepared, funnel, law, seed, trace) {}
  TraceProof proof;
};

ChunkProver::ChunkProver(const PreparedScene& prepared, const Funnel& funnel, ControlLaw law, std::uint64_t seed,
                         const RunTrace& trace)
    : impl_(std::make_unique<Impl>(prepared, funnel, law, seed, trace)) {}

ChunkProver::~ChunkProver() = default;

ChunkProof ChunkProver::prove(const Phase& phase, const std::vector<std::size_t>& knots, std::size_t first,
                              std::size_t last, const ChunkStart& start,
                              const std::function<bool(std::size_t)>& resume) {
  return impl_->proof.prove(phase, knots, first, last, start, resume);
}

}  // namespace certnav
