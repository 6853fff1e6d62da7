#include "trace_proof.hpp"

#include "trace_proof_impl.hpp"

#include <algorithm>
#include <cmath>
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

namespace detail {

ChunkProof TraceProof::prove(const Phase& phase, const std::vector<std::size_t>& knots, std::size_t first,
                             std::size_t last, const ChunkStart& start,
                             const std::function<bool(std::size_t)>& resume) {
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

void TraceProof::enter(const Phase& phase) {
  if (entered_ == &phase) return;
  entered_ = &phase;
  if (phase.escape) {
    loop_.begin_escape(phase.escape->motion);
  } else {
    loop_.end_escape();
  }
  flow_.pull({&trace_, kPullRate_rad_s, kPullShare * delta(phase)});
}

void TraceProof::add_unproven(const Phase& phase, const Chain& chain, std::vector<std::size_t>& group) const {
  for (const ProvenPiece& piece : chain.pieces) {
    const std::vector<double>& bound = piece.enclosure.robot_bound;
    for (std::size_t i = 0; i < bound.size(); ++i) {
      if (!(bound[i] <= delta(phase)) && std::find(group.begin(), group.end(), i) == group.end()) group.push_back(i);
    }
  }
  std::sort(group.begin(), group.end());
}

void TraceProof::record(const Phase& phase, const Knot& a, const Knot& b, const DefectEnclosure& e) {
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

void TraceProof::rows_on_x(std::size_t first, std::size_t last, const std::vector<ProvenPiece>& pieces) {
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

}  // namespace detail

// (made in place: TraceProof's members refer to each other, so it is never moved)
struct ChunkProver::Impl {
  Impl(const PreparedScene& prepared, const Funnel& funnel, ControlLaw law, std::uint64_t seed, const RunTrace& trace)
      : proof(prepared, funnel, law, seed, trace) {}
  detail::TraceProof proof;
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
